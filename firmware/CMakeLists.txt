# Firmware: builds unchanged for the host (unit tests, simulator) and for Cortex-M4F.
# Nothing here includes host headers; the only dependency outward is hal/'s interfaces.
add_subdirectory(cable)
add_subdirectory(fixed_point)
