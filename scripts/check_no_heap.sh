#!/usr/bin/env bash
# Fails if an ELF image or object file defines or references any heap entry point: malloc and friends,
# newlib's reentrant versions, _sbrk, C++ operator new/delete. Uses arm-none-eabi-nm -C (NM overrides it).
#   scripts/check_no_heap.sh file.elf|file.o ...
set -euo pipefail
nm_tool="${NM:-arm-none-eabi-nm}"
pattern='(^| )(_?_?(wrap_)?(malloc|free|calloc|realloc|memalign|aligned_alloc|posix_memalign|valloc|pvalloc)(_r)?|_sbrk(_r)?|operator new(\[\])?|operator delete(\[\])?)( |\(|$)'
status=0
for f in "$@"; do
  # -A: prefix each line with the file name; undefined references count as much as definitions.
  if hits=$("${nm_tool}" -C -A "$f" | grep -E "${pattern}"); then
    echo "check_no_heap: FAIL: $f uses the heap:" >&2
    echo "${hits}" >&2
    status=1
  else
    echo "check_no_heap: ok: $f has no heap symbols"
  fi
done
exit "${status}"
