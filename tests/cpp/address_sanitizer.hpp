#pragma once
// IBL_TEST_ASAN where the tests run under AddressSanitizer: GCC says so with __SANITIZE_ADDRESS__,
// clang 14 only through __has_feature.
#if defined(__SANITIZE_ADDRESS__)
#define IBL_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define IBL_TEST_ASAN 1
#endif
#endif
