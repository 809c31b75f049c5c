#pragma once
// Whether a test runs under AddressSanitizer (the APVERIFY_SANITIZE build),
// and how much longer a wall-clock limit may then be: the sanitizers slow
// the project's code about tenfold.
namespace apverify::test {

#if defined(__SANITIZE_ADDRESS__)
#define APVERIFY_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define APVERIFY_TEST_ASAN 1
#endif
#endif

#ifdef APVERIFY_TEST_ASAN
constexpr double kWallTimeScale = 10;
#else
constexpr double kWallTimeScale = 1;
#endif

}  // namespace apverify::test
