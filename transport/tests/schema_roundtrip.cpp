// Every field of every message survives plain -> Fast DDS type -> plain and plain -> Cyclone DDS
// type -> plain, bit for bit, through the code generated from farm.idl alone (idl/generate.py):
// the plain structs, both vendors' conversions and the field list (Schema<T>::fields). Each field
// gets a value of its own that differs from its default, so a field that a conversion skipped
// comes back as its default and fails.
//
// A program of its own, without GoogleTest and without the transport library: the
// schema.new_field_reaches_every_layer test (schema_new_field_test.py) builds it again from a
// scratch copy of the IDL with one field added. It prints every field's path, so that test can
// see the new field was visited.
//
// Exit status 0 when every check holds; each failure is printed.
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <type_traits>

#include "cyclone/farm_wire.h"
#include "fast/farm_wire.h"
#include "idl/farm_messages.h"

namespace farm::transport {
namespace {

int failures = 0;

void fail(const std::string& what) {
  ++failures;
  std::printf("FAIL %s\n", what.c_str());
}

// Distinct values, one per field visited (`n` counts them).
template <class M>
void fill(M& value, std::uint64_t& n, std::size_t max_bytes) {
  ++n;
  if constexpr (std::is_same_v<M, bool>) {
    value = true;
  } else if constexpr (std::is_floating_point_v<M>) {
    value = static_cast<M>(n) + static_cast<M>(1.0 / 3.0);
  } else if constexpr (std::is_enum_v<M>) {
    value = static_cast<M>(static_cast<std::underlying_type_t<M>>(0x80 + n % 0x7f));
  } else if constexpr (std::is_integral_v<M>) {
    // The top bit set and the low bits unique (as far as the width allows).
    using U = std::make_unsigned_t<M>;
    const U top = static_cast<U>(U{1} << (8 * sizeof(U) - 1));
    value = static_cast<M>(static_cast<U>(top | static_cast<U>(n)));
  } else if constexpr (std::is_same_v<M, std::string>) {
    value.clear();  // the longest the bound allows: none of it may be cut
    for (std::size_t i = 0; i < max_bytes; ++i)
      value.push_back(static_cast<char>('!' + (n * 7 + i) % 94));
  } else if constexpr (is_message<M>) {
    for_each_field<M>([&](const auto& field) { fill(value.*(field.member), n, field.max_bytes); });
  } else {
    static_assert(
        requires { std::tuple_size<M>::value; }, "a field type the test does not know");
    for (auto& element : value) fill(element, n, max_bytes);
  }
}

template <class M>
bool same(const M& a, const M& b) {
  if constexpr (std::is_floating_point_v<M>) {
    return std::memcmp(&a, &b, sizeof a) == 0;
  } else {
    return a == b;
  }
}

// Compares field by field; `path` names the field. Also checks the filled value is not the
// default (the filler reached the field).
template <class M>
void compare(const M& got, const M& want, const M& fresh, const std::string& path,
             const char* vendor, bool list) {
  if constexpr (is_message<M>) {
    for_each_field<M>([&](const auto& field) {
      compare(got.*(field.member), want.*(field.member), fresh.*(field.member),
              path + "." + std::string(field.name), vendor, list);
    });
  } else if constexpr (requires { std::tuple_size<M>::value; } && !std::is_same_v<M, std::string>) {
    for (std::size_t j = 0; j < want.size(); ++j)
      compare(got[j], want[j], fresh[j], path + "[" + std::to_string(j) + "]", vendor, list);
  } else {
    if (list) std::printf("field %s\n", path.c_str());
    if (same(want, fresh)) fail(path + ": the test value is the default");
    if (!same(got, want)) fail(path + ": lost on the way through " + vendor);
  }
}

template <class T>
void round_trip() {
  const std::string name(Schema<T>::name);
  T want;
  std::uint64_t n = 0;
  fill(want, n, 0);
  const T fresh{};

  T via_fast;
  typename fast_wire::Wire<T>::Type fast;
  fast_wire::to_wire(want, fast);
  fast_wire::from_wire(fast, via_fast);
  compare(via_fast, want, fresh, name, "Fast DDS", true);

  T via_cyclone;
  typename cyclone_wire::Wire<T>::Type cyclone{};
  cyclone_wire::to_wire(want, cyclone);
  cyclone_wire::from_wire(cyclone, via_cyclone);
  compare(via_cyclone, want, fresh, name, "Cyclone DDS", false);

  if (!(via_fast == want) || !(via_cyclone == want)) fail(name + ": operator== after the trip");
  std::printf("message %s: %zu fields, %llu values\n", name.c_str(), field_count<T>,
              static_cast<unsigned long long>(n));
}

}  // namespace
}  // namespace farm::transport

int main() {
  using namespace farm::transport;
  std::size_t types = 0;
  Messages::for_each([&](auto type) {
    round_trip<typename decltype(type)::type>();
    ++types;
  });
  if (types != kTopicCount) fail("Messages and Topic disagree");
  std::printf("%s: %zu message types, %d failures\n", failures ? "FAILED" : "OK", types, failures);
  return failures == 0 ? 0 : 1;
}
