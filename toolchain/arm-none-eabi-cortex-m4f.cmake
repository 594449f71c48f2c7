# Cross toolchain for Cortex-M4F (single-precision FPU), Debian's gcc-arm-none-eabi + newlib-nano; images
# tested under QEMU mps2-an386.
set(CMAKE_SYSTEM_PROCESSOR cortex-m4)
set(CDPR_MCU_FLAGS "-mcpu=cortex-m4 -mfpu=fpv4-sp-d16 -mfloat-abi=hard -mthumb")
set(CDPR_QEMU_MACHINE mps2-an386)
include("${CMAKE_CURRENT_LIST_DIR}/arm-none-eabi-common.cmake")
