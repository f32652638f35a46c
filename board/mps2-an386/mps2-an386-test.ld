/* Target test images: the board's memory, with a heap for the C library and the
   standard containers the test sources use. */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}
__stack_size = 64K;
__heap_size = 2M;
INCLUDE sections.ld
/* Static destructors register against this handle, which crtbegin.o would define; the
   images start without the C runtime's start files. */
PROVIDE_HIDDEN(__dso_handle = 0);
