# Cross toolchain for Cortex-M3 (no FPU, soft-float ABI), Debian's gcc-arm-none-eabi + newlib-nano: the
# fixed-point cable model's images, tested under QEMU mps2-an385 (the same board support as mps2-an386:
# the memory map, UARTs, SysTick clock and semihosting are alike; startup.S enables an FPU only if there is one).
set(CMAKE_SYSTEM_PROCESSOR cortex-m3)
set(CDPR_MCU_FLAGS "-mcpu=cortex-m3 -mfloat-abi=soft -mthumb")
set(CDPR_QEMU_MACHINE mps2-an385)
include("${CMAKE_CURRENT_LIST_DIR}/arm-none-eabi-common.cmake")
