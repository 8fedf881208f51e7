#pragma once
// DELMESH_TEST_SANITIZED is defined in AddressSanitizer builds (CI's second
// stage, Debug), where make_delaunay and the readers run some 20 times
// slower; tests that repeat what the main stage covers run smaller there.

#if defined(__SANITIZE_ADDRESS__)
#define DELMESH_TEST_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define DELMESH_TEST_SANITIZED 1
#endif
#endif

namespace delmesh::test {
#ifdef DELMESH_TEST_SANITIZED
inline constexpr bool kSanitized = true;
#else
inline constexpr bool kSanitized = false;
#endif
}  // namespace delmesh::test
