// tests/sim — every data member of the setup parameter structs, by structured binding, for
// comparing two setups member by member and for perturbing every member.
//
// How this catches a member added later: a structured binding must name exactly as many
// variables as the struct has members, so adding a member to DrumParams (LedgeParams,
// InclineParams, Material, Interaction, Psd, PsdClass, ContactLaw) stops this header from
// compiling ("only N names provided for structured binding") until the member is added here.
// Once it is, perturb() changes it and the round-trip test (test_setup_io.cpp) fails unless
// sim/setup_io.cpp binds it: an unbound member reads back with its default value.
#pragma once

#include "dem/contact.hpp"
#include "dem/factory.hpp"
#include "dem/material.hpp"
#include "dem/setups/drum.hpp"
#include "dem/setups/incline.hpp"
#include "dem/setups/ledge.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <sstream>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>

namespace fl::sim::test {

// clang-format off
inline auto members(dem::Material& m) { auto& [a, b, c, d] = m; return std::tie(a, b, c, d); }
inline auto members(dem::Interaction& i) { auto& [a, b, c, d] = i; return std::tie(a, b, c, d); }
inline auto members(dem::PsdClass& k) { auto& [a, b] = k; return std::tie(a, b); }
inline auto members(dem::Psd& p) { auto& [a, b] = p; return std::tie(a, b); }
inline auto members(dem::ContactLaw& l) {
  auto& [a, b, c, d, e, f, g, h] = l;
  return std::tie(a, b, c, d, e, f, g, h);
}
inline auto members(dem::DrumParams& p) {
  auto& [a1, a2, a3, a4, a5, a6, a7, a8, a9, a10, a11, a12, a13, a14, a15, a16, a17, a18, a19, a20, a21, a22,
         a23] = p;
  return std::tie(a1, a2, a3, a4, a5, a6, a7, a8, a9, a10, a11, a12, a13, a14, a15, a16, a17, a18, a19, a20, a21,
                  a22, a23);
}
inline auto members(dem::LedgeParams& p) {
  auto& [a1, a2, a3, a4, a5, a6, a7, a8, a9, a10, a11, a12, a13, a14, a15, a16, a17, a18, a19, a20, a21, a22, a23,
         a24, a25, a26, a27, a28] = p;
  return std::tie(a1, a2, a3, a4, a5, a6, a7, a8, a9, a10, a11, a12, a13, a14, a15, a16, a17, a18, a19, a20, a21,
                  a22, a23, a24, a25, a26, a27, a28);
}
inline auto members(dem::InclineParams& p) {
  auto& [a1, a2, a3, a4, a5, a6, a7, a8, a9, a10, a11, a12, a13, a14, a15, a16, a17, a18, a19, a20, a21, a22, a23,
         a24, a25, a26, a27, a28, a29, a30, a31, a32, a33, a34, a35, a36, a37, a38, a39, a40] = p;
  return std::tie(a1, a2, a3, a4, a5, a6, a7, a8, a9, a10, a11, a12, a13, a14, a15, a16, a17, a18, a19, a20, a21,
                  a22, a23, a24, a25, a26, a27, a28, a29, a30, a31, a32, a33, a34, a35, a36, a37, a38, a39, a40);
}
// clang-format on

template <class T>
concept Composite = requires(T& x) {
  members(x);
};

/// Every leaf member of a and b equal (bit for bit for doubles: the same value); each
/// difference is reported with its path of member indices ("#3.1" = 2nd member of the 3rd).
template <class T>
void expect_same(const T& a, const T& b, const std::string& path = "") {
  if constexpr (Composite<T>) {
    auto ta = members(const_cast<T&>(a));
    auto tb = members(const_cast<T&>(b));
    [&]<std::size_t... I>(std::index_sequence<I...>) {
      (expect_same(std::get<I>(ta), std::get<I>(tb), path + (path.empty() ? "#" : ".#") + std::to_string(I + 1)), ...);
    }
    (std::make_index_sequence<std::tuple_size_v<decltype(ta)>>{});
  } else if constexpr (std::is_same_v<T, std::vector<dem::PsdClass>>) {
    ASSERT_EQ(a.size(), b.size()) << "member " << path << " (PSD classes)";
    for (std::size_t k = 0; k < a.size(); ++k) expect_same(a[k], b[k], path + "[" + std::to_string(k) + "]");
  } else if constexpr (std::is_enum_v<T>) {
    EXPECT_EQ(static_cast<int>(a), static_cast<int>(b)) << "member " << path;
  } else {
    EXPECT_EQ(a, b) << "member " << path;
  }
}

/// Change every leaf member to a distinct valid value that differs from its current one:
/// numbers scaled by 1 + k/1000 (k counts the members; zeros become k * 1e-5), flags flipped,
/// enumerators advanced, integers and names extended.
template <class T>
void perturb(T& x, int& k) {
  ++k;
  if constexpr (Composite<T>) {
    auto t = members(x);
    std::apply([&](auto&... m) { (perturb(m, k), ...); }, t);
  } else if constexpr (std::is_same_v<T, std::vector<dem::PsdClass>>) {
    for (auto& c : x) perturb(c, k);
  } else if constexpr (std::is_same_v<T, double>) {
    x = x == 0.0 ? k * 1e-5 : x * (1.0 + k * 1e-3);
  } else if constexpr (std::is_same_v<T, bool>) {
    x = !x;
  } else if constexpr (std::is_enum_v<T>) {
    // Every enumeration here has 2 or 3 enumerators from 0.
    const int n = std::is_same_v<T, dem::RestitutionMapping> || std::is_same_v<T, dem::EndPlates> ? 2 : 3;
    x = static_cast<T>((static_cast<int>(x) + 1) % n);
  } else if constexpr (std::is_same_v<T, std::string>) {
    x += " #" + std::to_string(k);
  } else {
    static_assert(std::is_integral_v<T>, "perturb: a member type without a rule");
    x = static_cast<T>(x + k);
  }
}

}  // namespace fl::sim::test
