# What the arm-none-eabi toolchain files share (Debian's gcc-arm-none-eabi + newlib-nano); each sets
# CDPR_MCU_FLAGS (core, FPU, float ABI) and CDPR_QEMU_MACHINE before including this file.
set(CMAKE_SYSTEM_NAME Generic)

set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)
set(CMAKE_OBJCOPY arm-none-eabi-objcopy CACHE FILEPATH "")
set(CMAKE_SIZE arm-none-eabi-size CACHE FILEPATH "")
set(CMAKE_NM arm-none-eabi-nm CACHE FILEPATH "")
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)
# Read by cdpr_target_image.cmake (scripts/qemu_run.sh --machine) and firmware/target_tests.
set(CDPR_QEMU_MACHINE "${CDPR_QEMU_MACHINE}" CACHE STRING "QEMU machine the images run on")

# -Wstack-usage: no function frame above 512 bytes (an error in project code, which has -Werror); the images'
# whole-stack bounds are checked by tests/hardening/firmware_budgets.sh (docs/reliability.md).
set(CDPR_STACK_FLAGS "-fstack-usage -Wstack-usage=512")
set(CMAKE_C_FLAGS_INIT "${CDPR_MCU_FLAGS} -ffunction-sections -fdata-sections ${CDPR_STACK_FLAGS}")
set(CMAKE_CXX_FLAGS_INIT
    "${CDPR_MCU_FLAGS} -ffunction-sections -fdata-sections ${CDPR_STACK_FLAGS} -fno-exceptions -fno-rtti -fno-threadsafe-statics -fno-use-cxa-atexit")
set(CMAKE_ASM_FLAGS_INIT "${CDPR_MCU_FLAGS}")
# Any use of the heap fails the link: the wrapped symbols are never defined.
set(CMAKE_EXE_LINKER_FLAGS_INIT
    "${CDPR_MCU_FLAGS} --specs=nano.specs -nostartfiles -Wl,--gc-sections -Wl,--wrap=malloc,--wrap=free,--wrap=calloc,--wrap=realloc,--wrap=_sbrk,--wrap=_malloc_r,--wrap=_free_r")

set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
