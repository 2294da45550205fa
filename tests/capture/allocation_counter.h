#pragma once
// Heap allocations made by the calling thread, to show that streaming allocates nothing
// per frame: the global operator new replaced (the one portable hook). Include this in
// exactly one source file of a test or benchmark program.
#include <cstdint>
#include <cstdlib>
#include <new>

thread_local uint64_t gAllocations = 0;

// GCC 12 takes the replaced operator delete's free() for a mismatch with new; the pair
// is malloc/free throughout, as the standard allows for a replacement.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(size_t n) {
    ++gAllocations;
    if (void* p = std::malloc(n ? n : 1)) return p;
    throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop
