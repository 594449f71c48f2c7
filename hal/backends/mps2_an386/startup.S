/* Reset entry for QEMU mps2-an386 (and mps2-an385, its Cortex-M3 sibling). Written in assembly so that
   nothing compiled from C++ (which may use VFP registers anywhere) runs before the FPU is enabled. The
   core and FPU come from the compiler flags (-mcpu, -mfpu). */
  .syntax unified
  .thumb

  .equ CPACR, 0xE000ED88
  .equ STACK_PAINT, 0xA5A5A5A5   /* must match kStackPaint in stack_usage.cc */

  .section .text.Reset_Handler, "ax", %progbits
  .global Reset_Handler
  .type Reset_Handler, %function
  .thumb_func
Reset_Handler:
#if defined(__ARM_FP)
  /* Full access to CP10 and CP11 (the FPU): CPACR |= 0xF << 20, then barriers so the next instruction
     sees it. A soft-float build for a core without an FPU (Cortex-M3, mps2-an385) skips this. */
  ldr r0, =CPACR
  ldr r1, [r0]
  orr r1, r1, #(0xF << 20)
  str r1, [r0]
  dsb
  isb
#endif

  /* Copy .data from flash. */
  ldr r0, =__data_start
  ldr r1, =__data_end
  ldr r2, =__data_load
1:
  cmp r0, r1
  bhs 2f
  ldr r3, [r2], #4
  str r3, [r0], #4
  b 1b
2:
  /* Zero .bss. */
  ldr r0, =__bss_start
  ldr r1, =__bss_end
  movs r3, #0
3:
  cmp r0, r1
  bhs 4f
  str r3, [r0], #4
  b 3b
4:
  /* Paint the stack reserve below the current stack pointer (the reset value of MSP, __stack_top). */
  ldr r0, =__stack_limit
  mov r1, sp
  sub r1, r1, #64          /* leave the words this code and its callee frame may use */
  ldr r3, =STACK_PAINT
5:
  cmp r0, r1
  bhs 6f
  str r3, [r0], #4
  b 5b
6:
  bl cdpr_board_start      /* static constructors, main, exit; never returns */
7:
  b 7b
  .size Reset_Handler, . - Reset_Handler
