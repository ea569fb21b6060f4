#!/usr/bin/env bash
# Create the peer benchmarks' virtual environments next to this script:
#   .venv-tsid   from requirements-tsid.txt   (for tsid_tick.py)
#   .venv-placo  from requirements-placo.txt  (for placo_tick.py)
# Each needs its own Pinocchio, so neither shares footfall's .venv. Idempotent: a venv is
# left alone while its stamp file is newer than its requirements file; otherwise it is
# rebuilt from scratch. Usage: setup.sh [tsid|placo ...]  (default: both).
# PYTHON selects the interpreter (default python3.11). libtsid has no wheel on PyPI for
# CPython 3.11: pip compiles it from source (the TSID venv takes about 6 minutes on 2 cores).
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
python="${PYTHON:-python3.11}"
peers=("$@")
if [ ${#peers[@]} -eq 0 ]; then
    peers=(tsid placo)
fi

for peer in "${peers[@]}"; do
    case "$peer" in
        tsid | placo) ;;
        *)
            echo "setup.sh: unknown peer '$peer' (tsid or placo)" >&2
            exit 2
            ;;
    esac
    requirements="$here/requirements-$peer.txt"
    venv="$here/.venv-$peer"
    stamp="$venv/.installed"
    if [ -f "$stamp" ] && [ "$stamp" -nt "$requirements" ]; then
        echo "setup.sh: $venv is up to date"
        continue
    fi
    echo "setup.sh: creating $venv"
    start=$(date +%s)
    rm -rf "$venv"
    "$python" -m venv "$venv"
    # PIP_CONSTRAINT reaches pip's isolated build environments too: libtsid, compiled from
    # its sdist, must be built against the pinned Pinocchio, not the newest one. For the
    # same reason --no-cache-dir: a libtsid wheel cached from a build against another
    # Pinocchio would install without error and crash at run time.
    PIP_CONSTRAINT="$requirements" "$venv/bin/python" -m pip install --quiet \
        --disable-pip-version-check --no-cache-dir -r "$requirements"
    touch "$stamp"
    echo "setup.sh: $venv ready in $(($(date +%s) - start)) s, $(du -sh "$venv" | cut -f1)"
done
