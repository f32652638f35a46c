// A GoogleTest-compatible subset for the target tests: the host's control and
// identification test sources compile unchanged against it and run on the emulated
// Cortex-M4 under QEMU, where GoogleTest itself (threads, files, exceptions) cannot.
// It covers what those sources use: TEST, TYPED_TEST over testing::Types, the EXPECT_ and
// ASSERT_ comparisons with streamed messages, and RecordProperty. Output goes through
// the C library to semihosting; the exit code is the number of failed tests (capped).
#pragma once

#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace testing {

class Message {
 public:
  template <typename T>
  Message& operator<<(const T& value);
  const std::string& str() const { return text_; }

 private:
  std::string text_;
};

namespace internal {

template <typename T>
std::string print(const T& value) {
  char buffer[64];
  if constexpr (std::is_same_v<T, bool>) {
    return value ? "true" : "false";
  } else if constexpr (std::is_enum_v<T>) {
    std::snprintf(buffer, sizeof buffer, "%lld", static_cast<long long>(value));
  } else if constexpr (std::is_floating_point_v<T>) {
    std::snprintf(buffer, sizeof buffer, "%.9g", static_cast<double>(value));
  } else if constexpr (std::is_integral_v<T> && std::is_signed_v<T>) {
    std::snprintf(buffer, sizeof buffer, "%lld", static_cast<long long>(value));
  } else if constexpr (std::is_integral_v<T>) {
    std::snprintf(buffer, sizeof buffer, "%llu", static_cast<unsigned long long>(value));
  } else if constexpr (std::is_convertible_v<const T&, const char*>) {
    const char* text = value;
    return text != nullptr ? std::string(text) : std::string("(null)");
  } else if constexpr (std::is_convertible_v<const T&, std::string>) {
    return std::string(value);
  } else if constexpr (std::is_pointer_v<T>) {
    std::snprintf(buffer, sizeof buffer, "%p", static_cast<const void*>(value));
  } else {
    return "(a value)";
  }
  return buffer;
}

struct AssertionResult {
  bool ok;
  std::string message;
  explicit operator bool() const { return ok; }
};

template <typename A, typename B, typename Compare>
AssertionResult compare(const A& a, const B& b, const char* a_text, const char* b_text,
                        const char* op, Compare c) {
  if (c(a, b)) {
    return {true, {}};
  }
  return {false, std::string("expected ") + a_text + " " + op + " " + b_text + ", got " + print(a) +
                     " vs " + print(b)};
}

template <typename T>
AssertionResult near(T a, T b, T tolerance, const char* a_text, const char* b_text) {
  if (std::fabs(a - b) <= tolerance) {
    return {true, {}};
  }
  return {false, std::string(a_text) + " and " + b_text + " differ by " + print(std::fabs(a - b)) +
                     ", more than " + print(tolerance) + " (" + print(a) + " vs " + print(b) + ")"};
}

// Within 4 units in the last place, as GoogleTest's FLOAT_EQ and DOUBLE_EQ.
template <typename T>
AssertionResult ulp_equal(T a, T b, const char* a_text, const char* b_text) {
  const T scale = std::fmax(std::fabs(a), std::fabs(b));
  const T tolerance = 4 * std::numeric_limits<T>::epsilon() * scale;
  if (a == b || std::fabs(a - b) <= tolerance) {
    return {true, {}};
  }
  return {false, std::string(a_text) + " != " + b_text + ": " + print(a) + " vs " + print(b)};
}

class Reporter {
 public:
  Reporter(const char* file, int line, std::string what, bool fatal)
      : file_(file), line_(line), what_(std::move(what)), fatal_(fatal) {}
  void operator=(const Message& message) const;  // NOLINT: the macros' idiom, as GoogleTest's

 private:
  const char* file_;
  int line_;
  std::string what_;
  bool fatal_;
};

}  // namespace internal

template <typename T>
Message& Message::operator<<(const T& value) {
  text_ += internal::print(value);
  return *this;
}

class Test {
 public:
  Test() = default;
  Test(const Test&) = delete;
  Test& operator=(const Test&) = delete;
  virtual ~Test() = default;
  virtual void SetUp() {}
  virtual void TearDown() {}
  virtual void TestBody() = 0;
  template <typename T>
  static void RecordProperty(const std::string& key, const T& value) {
    std::printf("  property %s = %s\n", key.c_str(), internal::print(value).c_str());
  }
};

template <typename... T>
struct Types {};

template <typename T>
class TestWithParam : public Test {
 public:
  using ParamType = T;
  const T& GetParam() const { return param_; }
  void set_param(const T& p) { param_ = p; }

 private:
  T param_{};
};

template <typename... A>
std::vector<std::common_type_t<A...>> Values(A... values) {
  return {values...};
}

namespace internal {
using Factory = std::function<Test*()>;
bool register_test(const char* suite, const char* name, Factory factory);

template <template <typename> class Fixture, typename... T>
bool register_typed(const char* suite, const char* name, Types<T...> /*types*/) {
  (register_test(suite, name, []() -> Test* { return new Fixture<T>(); }), ...);
  return true;
}

// TEST_P bodies wait here until INSTANTIATE_TEST_SUITE_P gives them their values.
template <typename Suite>
std::vector<std::pair<const char*, std::function<Suite*()>>>& parameterised() {
  static std::vector<std::pair<const char*, std::function<Suite*()>>> tests;
  return tests;
}
template <typename Suite, typename Fixture>
bool register_parameterised(const char* name) {
  parameterised<Suite>().emplace_back(name, []() -> Suite* { return new Fixture(); });
  return true;
}
template <typename Suite>
bool instantiate(const char* suite, const std::vector<typename Suite::ParamType>& values) {
  for (const auto& [name, make] : parameterised<Suite>()) {
    for (const auto& v : values) {
      register_test(suite, name, [make = make, v]() -> Test* {
        Suite* t = make();
        t->set_param(v);
        return t;
      });
    }
  }
  return true;
}
}  // namespace internal

int run_all_tests();

}  // namespace testing

#define RUN_ALL_TESTS() ::testing::run_all_tests()

#define SAW_GTEST_CLASS_(suite, name) suite##_##name##_Test

#define TEST(suite, name)                                                          \
  class SAW_GTEST_CLASS_(suite, name) final : public ::testing::Test {             \
   public:                                                                         \
    void TestBody() override;                                                      \
  };                                                                               \
  [[maybe_unused]] static const bool suite##_##name##_registered =                 \
      ::testing::internal::register_test(#suite, #name, []() -> ::testing::Test* { \
        return new SAW_GTEST_CLASS_(suite, name)();                                \
      });                                                                          \
  void SAW_GTEST_CLASS_(suite, name)::TestBody()

#define TYPED_TEST_SUITE(suite, types) using suite##_Types_ = types

#define TYPED_TEST(suite, name)                                                             \
  template <typename gtest_TypeParam_>                                                      \
  class SAW_GTEST_CLASS_(suite, name) final : public suite<gtest_TypeParam_> {              \
   public:                                                                                  \
    using TypeParam = gtest_TypeParam_;                                                     \
    void TestBody() override;                                                               \
  };                                                                                        \
  [[maybe_unused]] static const bool suite##_##name##_registered =                          \
      ::testing::internal::register_typed<SAW_GTEST_CLASS_(suite, name)>(#suite, #name,     \
                                                                         suite##_Types_{}); \
  template <typename gtest_TypeParam_>                                                      \
  void SAW_GTEST_CLASS_(suite, name)<gtest_TypeParam_>::TestBody()

#define TEST_P(suite, name)                                                                     \
  class SAW_GTEST_CLASS_(suite, name) final : public suite {                                    \
   public:                                                                                      \
    void TestBody() override;                                                                   \
  };                                                                                            \
  [[maybe_unused]] static const bool suite##_##name##_registered =                              \
      ::testing::internal::register_parameterised<suite, SAW_GTEST_CLASS_(suite, name)>(#name); \
  void SAW_GTEST_CLASS_(suite, name)::TestBody()

#define INSTANTIATE_TEST_SUITE_P(prefix, suite, values)                \
  [[maybe_unused]] static const bool prefix##_##suite##_instantiated = \
      ::testing::internal::instantiate<suite>(#prefix "/" #suite, values)

#define SAW_GTEST_CHECK_(result_expr, fatal, on_fail)                                    \
  if (const ::testing::internal::AssertionResult gtest_r_ = (result_expr); gtest_r_) {   \
  } else                                                                                 \
    on_fail ::testing::internal::Reporter(__FILE__, __LINE__, gtest_r_.message, fatal) = \
        ::testing::Message()

#define SAW_GTEST_CMP_(a, b, op, fatal, on_fail)                                         \
  SAW_GTEST_CHECK_(                                                                      \
      ::testing::internal::compare((a), (b), #a, #b, #op,                                \
                                   [](const auto& x, const auto& y) { return x op y; }), \
      fatal, on_fail)

#define SAW_GTEST_BOOL_(c, expected, fatal, on_fail)                            \
  SAW_GTEST_CHECK_((::testing::internal::AssertionResult{                       \
                       static_cast<bool>(c) == (expected),                      \
                       std::string("expected ") + #c + " to be " + #expected}), \
                   fatal, on_fail)

#define EXPECT_EQ(a, b) SAW_GTEST_CMP_(a, b, ==, false, )
#define EXPECT_NE(a, b) SAW_GTEST_CMP_(a, b, !=, false, )
#define EXPECT_LT(a, b) SAW_GTEST_CMP_(a, b, <, false, )
#define EXPECT_LE(a, b) SAW_GTEST_CMP_(a, b, <=, false, )
#define EXPECT_GT(a, b) SAW_GTEST_CMP_(a, b, >, false, )
#define EXPECT_GE(a, b) SAW_GTEST_CMP_(a, b, >=, false, )
#define EXPECT_TRUE(c) SAW_GTEST_BOOL_(c, true, false, )
#define EXPECT_FALSE(c) SAW_GTEST_BOOL_(c, false, false, )
#define EXPECT_NEAR(a, b, t) \
  SAW_GTEST_CHECK_(::testing::internal::near<double>((a), (b), (t), #a, #b), false, )
#define EXPECT_FLOAT_EQ(a, b) \
  SAW_GTEST_CHECK_(::testing::internal::ulp_equal<float>((a), (b), #a, #b), false, )
#define EXPECT_DOUBLE_EQ(a, b) \
  SAW_GTEST_CHECK_(::testing::internal::ulp_equal<double>((a), (b), #a, #b), false, )

#define ASSERT_EQ(a, b) SAW_GTEST_CMP_(a, b, ==, true, return )
#define ASSERT_NE(a, b) SAW_GTEST_CMP_(a, b, !=, true, return )
#define ASSERT_LT(a, b) SAW_GTEST_CMP_(a, b, <, true, return )
#define ASSERT_LE(a, b) SAW_GTEST_CMP_(a, b, <=, true, return )
#define ASSERT_GT(a, b) SAW_GTEST_CMP_(a, b, >, true, return )
#define ASSERT_GE(a, b) SAW_GTEST_CMP_(a, b, >=, true, return )
#define ASSERT_TRUE(c) SAW_GTEST_BOOL_(c, true, true, return )
#define ASSERT_FALSE(c) SAW_GTEST_BOOL_(c, false, true, return )
#define ASSERT_NEAR(a, b, t) \
  SAW_GTEST_CHECK_(::testing::internal::near<double>((a), (b), (t), #a, #b), true, return )
