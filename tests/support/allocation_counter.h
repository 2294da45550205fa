#pragma once
// Heap allocations, to show that a per-frame path allocates nothing: the global operator
// new replaced (the one portable hook), every form of it. Include this in exactly one
// source file of a test or benchmark program.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <new>

namespace st::test {
// By every thread (a stage may hand work to others) and by the calling thread alone
// (where other threads, such as a capture thread, allocate on their own).
inline std::atomic<uint64_t> allocations{0};
inline thread_local uint64_t threadAllocations = 0;
}  // namespace st::test

// GCC 12 takes the replaced operator delete's free() for a mismatch with new; the pair
// is malloc/free throughout, as the standard allows for a replacement.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t n) {
    ++st::test::allocations;
    ++st::test::threadAllocations;
    if (void* p = std::malloc(n ? n : 1)) return p;
    throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, std::align_val_t a) {
    ++st::test::allocations;
    ++st::test::threadAllocations;
    const std::size_t al = std::size_t(a);
    if (void* p = std::aligned_alloc(al, (n + al - 1) / al * al)) return p;
    throw std::bad_alloc();
}
void* operator new[](std::size_t n, std::align_val_t a) { return operator new(n, a); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop
