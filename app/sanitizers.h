// STEWART_SANITIZED: defined when this build runs under a sanitizer (ASan,
// TSan, MSan), whose runtime replaces malloc and checks for leaks at exit.
#pragma once

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define STEWART_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || \
    __has_feature(memory_sanitizer)
#define STEWART_SANITIZED 1
#endif
#endif
