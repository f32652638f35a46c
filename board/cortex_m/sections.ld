/* The sections every Cortex-M image shares. A board's script defines the FLASH and RAM
   regions and the stack size (__stack_size), then INCLUDEs this file. */
ENTRY(reset_handler)

SECTIONS
{
  .text : ALIGN(4)
  {
    KEEP(*(.vectors))
    *(.text .text.*)
    *(.rodata .rodata.*)
    . = ALIGN(4);
    __init_array_start = .;
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array))
    __init_array_end = .;
  } > FLASH

  .ARM.exidx :
  {
    __exidx_start = .;
    *(.ARM.exidx* .gnu.linkonce.armexidx.*)
    __exidx_end = .;
  } > FLASH

  .data : ALIGN(4)
  {
    __data_start = .;
    *(.data .data.*)
    . = ALIGN(4);
    __data_end = .;
  } > RAM AT > FLASH
  __data_load = LOADADDR(.data);

  .bss (NOLOAD) : ALIGN(4)
  {
    __bss_start = .;
    *(.bss .bss.*)
    *(COMMON)
    . = ALIGN(4);
    __bss_end = .;
  } > RAM

  /* Kept across a reset: the reset cause and the emulated board's parameter flash. */
  .noinit (NOLOAD) : ALIGN(4) { *(.noinit .noinit.*) } > RAM

  /* A heap exists only where a board script asks for one (test images). */
  .heap (NOLOAD) : ALIGN(8)
  {
    end = .;
    __heap_start = .;
    . += DEFINED(__heap_size) ? __heap_size : 0;
    __heap_end = .;
  } > RAM

  .stack (NOLOAD) : ALIGN(8)
  {
    __stack_bottom = .;
    . += __stack_size;
    __stack_top = .;
  } > RAM
}
