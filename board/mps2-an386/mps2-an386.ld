/* mps2-an386 under QEMU: 4 MiB of code RAM at 0 (the image loads there, as into
   flash) and 4 MiB of data RAM at 0x20000000. */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}
__stack_size = DEFINED(__stack_size) ? __stack_size : 8K;
INCLUDE sections.ld
