#pragma once
// ThreadSanitizer's suppressions for a process that runs LCM's udpm provider. Include it in the
// main file of each such executable, and only there: it defines the hook ThreadSanitizer calls.
//
// glib (the udpm provider's event loop) is not instrumented: its lazily allocated static mutexes
// look like races to ThreadSanitizer. Our own code is not suppressed.

#if defined(__SANITIZE_THREAD__)
extern "C" const char* __tsan_default_suppressions() { return "race:libglib-2.0.so\n"; }
#endif
