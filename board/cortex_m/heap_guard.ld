/* Heap-free images: the link fails if anything pulled in an allocator. */
ASSERT(!DEFINED(malloc) && !DEFINED(_malloc_r) && !DEFINED(_Znwj) && !DEFINED(_Znaj)
       && !DEFINED(_sbrk) && !DEFINED(free),
       "heap: an allocator was linked into a heap-free image")
