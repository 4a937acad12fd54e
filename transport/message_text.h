#pragma once
// Text of any sample, through the field list generated from idl/farm.idl (Schema<T>::fields), so
// a field added to the IDL shows up here with no edit:
//   describe(sample)  one line for logs and test failures:
//                     TurbineCommand{turbine_id=3, step=7, pitch_command_rad=0.1, ...}
//                     (arrays as [a, b, ...], nested samples in braces);
//   csv_header<T>()   one column per scalar, arrays and nested samples flattened with their
//                     path: block,step,count,measurements[0].turbine_id,...;
//   csv_row(sample)   the values in the header's order.
// Numbers: integers in decimal (octets too, not as characters), enums as their integer,
// booleans as true/false, doubles with 17 significant digits (they read back to the same
// double; inf, -inf and nan as printf writes them). Strings: quoted, with " doubled (CSV).
#include <array>
#include <cstdint>
#include <cstdio>
#include <string>
#include <type_traits>

#include "idl/farm_messages.h"

namespace farm::transport {

namespace message_text_detail {

template <class M>
constexpr bool kIsArray = false;
template <class E, std::size_t N>
constexpr bool kIsArray<std::array<E, N>> = true;

template <class M>
std::string scalar(const M& value) {
  if constexpr (std::is_same_v<M, std::string>) {
    std::string out = "\"";
    for (char c : value) {
      if (c == '"') out.push_back('"');
      out.push_back(c);
    }
    return out + "\"";
  } else if constexpr (std::is_same_v<M, bool>) {
    return value ? "true" : "false";
  } else if constexpr (std::is_enum_v<M>) {
    return scalar(static_cast<std::underlying_type_t<M>>(value));
  } else if constexpr (std::is_floating_point_v<M>) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.17g", static_cast<double>(value));
    return buffer;
  } else if constexpr (std::is_signed_v<M>) {
    return std::to_string(static_cast<long long>(value));
  } else {
    return std::to_string(static_cast<unsigned long long>(value));
  }
}

// Calls f(path, text) for every scalar inside `value`, in field order.
template <class M, class F>
void scalars(const M& value, const std::string& path, F& f) {
  if constexpr (is_message<M>) {
    for_each_field<M>([&](const auto& field) {
      scalars(value.*(field.member),
              path.empty() ? std::string(field.name) : path + "." + std::string(field.name), f);
    });
  } else if constexpr (kIsArray<M>) {
    for (std::size_t j = 0; j < value.size(); ++j)
      scalars(value[j], path + "[" + std::to_string(j) + "]", f);
  } else {
    f(path, scalar(value));
  }
}

template <class M>
std::string describe_value(const M& value) {
  if constexpr (is_message<M>) {
    std::string out = std::string(Schema<M>::name) + "{";
    bool first = true;
    for_each_field<M>([&](const auto& field) {
      out += (first ? "" : ", ") + std::string(field.name) + "=" +
             describe_value(value.*(field.member));
      first = false;
    });
    return out + "}";
  } else if constexpr (kIsArray<M>) {
    std::string out = "[";
    for (std::size_t j = 0; j < value.size(); ++j)
      out += (j ? ", " : "") + describe_value(value[j]);
    return out + "]";
  } else {
    return scalar(value);
  }
}

}  // namespace message_text_detail

template <class T>
requires is_message<T> std::string describe(const T& sample) {
  return message_text_detail::describe_value(sample);
}

template <class T>
requires is_message<T> std::string csv_header() {
  std::string out;
  auto column = [&](const std::string& path, const std::string&) {
    out += (out.empty() ? "" : ",") + path;
  };
  message_text_detail::scalars(T{}, "", column);
  return out;
}

template <class T>
requires is_message<T> std::string csv_row(const T& sample) {
  std::string out;
  bool first = true;
  auto column = [&](const std::string&, const std::string& text) {
    out += (first ? "" : ",") + text;
    first = false;
  };
  message_text_detail::scalars(sample, "", column);
  return out;
}

}  // namespace farm::transport
