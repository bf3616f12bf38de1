#!/usr/bin/env bash
# Fills fuzz/corpus/<target>/ from the project's fixtures and ../shared/robots.
set -euo pipefail
cd "$(dirname "$0")"
for t in loader lint fix; do
    mkdir -p "corpus/$t"
    find ../fixtures ../../shared/robots -name '*.urdf' -size -200k 2>/dev/null | while read -r f; do
        cp "$f" "corpus/$t/$(echo "$f" | tr '/.' '__')"
    done
done
mkdir -p corpus/mesh
i=0
find ../fixtures ../../shared/robots \( -iname '*.stl' -o -iname '*.obj' -o -iname '*.dae' \) -size -100k 2>/dev/null | while read -r f; do
    case "${f,,}" in
        *.stl) k='\x00' ;;
        *.obj) k='\x01' ;;
        *) k='\x02' ;;
    esac
    { printf "$k"; cat "$f"; } > "corpus/mesh/seed_$((i++))"
done
