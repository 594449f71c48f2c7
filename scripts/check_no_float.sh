#!/usr/bin/env bash
# Fails if an ELF image or object file defines or references any floating-point routine: the ARM EABI
# soft-float helpers (__aeabi_f*, __aeabi_d*, the conversions __aeabi_*2f / *2d / f2* / d2*), libgcc's
# generic ones (__addsf3, __muldf3, __floatsisf, __fixdfsi, __eqsf2, ...) and any libm entry (sqrtf, expf,
# log, ...). The proof that a fixed-point image has no float in its code path. Uses arm-none-eabi-nm (NM
# overrides it).
#   scripts/check_no_float.sh file.elf|file.o ...
set -euo pipefail
nm_tool="${NM:-arm-none-eabi-nm}"
helpers='__aeabi_(f|d)[a-z0-9]+|__aeabi_[a-z0-9]+2(f|d)|__aeabi_(f|d)2[a-z0-9]+'
libgcc='__(add|sub|mul|div|neg|cmp|unord|eq|ne|lt|le|gt|ge)(s|d|t)f[23]|__(extend|trunc)[a-z]+f2|__float(un)?[sdt]i[sdt]f|__fix(uns)?[sdt]f[sdt]i|__pow[sd]i2'
libm='(sqrt|exp|expm1|log|log1p|log2|log10|pow|sin|cos|tan|sinh|cosh|tanh|asinh|acosh|atanh|atan2?|asin|acos|hypot|fabs|floor|ceil|round|fmod|frexp|ldexp|modf|scalbn|copysign)(f|l)?'
pattern="(^| )(${helpers}|${libgcc}|${libm})$"
status=0
for f in "$@"; do
  if hits=$("${nm_tool}" -A "$f" | grep -E "${pattern}"); then
    echo "check_no_float: FAIL: $f links floating-point code:" >&2
    echo "${hits}" >&2
    status=1
  else
    echo "check_no_float: ok: $f has no floating-point symbols"
  fi
done
exit "${status}"
