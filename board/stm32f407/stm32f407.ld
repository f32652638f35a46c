/* STM32F407xG: 1 MiB flash at 0x08000000, 128 KiB SRAM (SRAM1 112 KiB + SRAM2 16 KiB,
   contiguous) at 0x20000000. The 64 KiB CCM RAM is not used.

   Flash layout (sectors from RM0090 table 5; board.hpp says the same):
     sector 0   0x08000000  16 KiB  BOOT: the vector table, where the chip boots from
     sector 1   0x08004000  16 KiB  parameter store, copy A  -- never linked
     sector 2   0x08008000  16 KiB  parameter store, copy B  -- never linked
     sector 3.. 0x0800C000          FLASH: code, constants, .data's load image
   The store's sectors sit between the two regions, so no output section can be placed
   in them and an erase never touches the image. The cost is the rest of sector 0. */
MEMORY
{
  BOOT (rx)  : ORIGIN = 0x08000000, LENGTH = 16K
  FLASH (rx) : ORIGIN = 0x0800C000, LENGTH = 1024K - 48K
  RAM (rwx)  : ORIGIN = 0x20000000, LENGTH = 128K
}

__parameter_store_start = 0x08004000;
__parameter_store_end = 0x0800C000;

/* The main stack. Four interrupt levels (clock wrap, link, 5 ms, 40 ms) nest over the
   background, each with a 104-byte frame (FPU context). GCC's -fcallgraph-info=su gives
   at most 1.3 KiB for the background (a SET that rebuilds the tuner), 0.6 KiB for the
   5 ms tick and 0.5 KiB for the 40 ms tick: about 2.8 KiB together, so 4 KiB. */
__stack_size = 5K;

/* The budgets (docs/targets.md): the link fails beyond them. The flash budget is sectors
   3 and 4 (16 + 64 KiB), so that the image never reaches the 128 KiB sectors and an
   update erases two sectors. The RAM budget is 24 KiB, a fifth of the chip: the whole
   log's pass memory and geometry (issue 17) did not fit the 16 KiB it was before. */
__flash_budget = 80K;
__ram_budget = 24K;

SECTIONS
{
  .boot : ALIGN(4)
  {
    KEEP(*(.vectors))
  } > BOOT

  /* The image links with --orphan-handling=error, so every input section is named here
     or in sections.ld. The linker's own stubs (ARM/Thumb interworking, VFP11 erratum,
     BX veneers) and the IFUNC tables are empty on a Thumb-2 M4 without ifuncs; should
     one ever fill, it goes first in FLASH, which __flash_used counts. */
  .stubs : ALIGN(4)
  {
    *(.glue_7) *(.glue_7t) *(.vfp11_veneer) *(.v4_bx)
    *(.iplt) *(.igot.plt) *(.rel.iplt)
  } > FLASH
}

INCLUDE sections.ld

/* Not loaded: the toolchain's notes and the debug information (newlib's, and the
   image's own in a build with -g). */
SECTIONS
{
  .comment 0 : { *(.comment) }
  .ARM.attributes 0 : { KEEP(*(.ARM.attributes)) }
  .debug_aranges 0 : { *(.debug_aranges) }
  .debug_info 0 : { *(.debug_info) }
  .debug_abbrev 0 : { *(.debug_abbrev) }
  .debug_line 0 : { *(.debug_line) }
  .debug_line_str 0 : { *(.debug_line_str) }
  .debug_frame 0 : { *(.debug_frame) }
  .debug_str 0 : { *(.debug_str) }
  .debug_str_offsets 0 : { *(.debug_str_offsets) }
  .debug_loc 0 : { *(.debug_loc) }
  .debug_loclists 0 : { *(.debug_loclists) }
  .debug_ranges 0 : { *(.debug_ranges) }
  .debug_rnglists 0 : { *(.debug_rnglists) }
  .debug_addr 0 : { *(.debug_addr) }
  .debug_macro 0 : { *(.debug_macro) }
}

__flash_used = SIZEOF(.boot) + (__data_load + (__data_end - __data_start) - ORIGIN(FLASH));
__ram_used = __stack_top - ORIGIN(RAM);

ASSERT(SIZEOF(.boot) > 0, "the vector table is missing from sector 0")
ASSERT(ADDR(.text) >= __parameter_store_end, "code placed in the parameter sectors")
ASSERT(__flash_used <= __flash_budget, "flash budget exceeded: text + data above 80 KiB")
ASSERT(__ram_used <= __ram_budget, "RAM budget exceeded: data + bss + noinit + stack above 24 KiB")
