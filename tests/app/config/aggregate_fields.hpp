// Compile-time field lists of plain aggregates (structs of public members, no bases, no C arrays), for tests that
// check a struct against a table of its fields: fieldCount<T>() is the largest N for which T{x1, ..., xN} compiles
// with each x convertible to anything (a nested aggregate takes one x, as it converts directly), and
// fieldNames<T>() reads each member's name from the compiler's text of a template argument &object.member
// (GCC and Clang print it in __PRETTY_FUNCTION__), through a structured binding of fieldCount<T>() names.
// A C array member would take one x per element and break the binding: the build then fails, it cannot pass.
#pragma once

#include <array>
#include <cstddef>
#include <string_view>
#include <utility>

namespace riftlab::test {

namespace aggregate_detail {

struct AnyValue {
    template <class U>
    operator U() const;  // never defined: only used in unevaluated requires-expressions
};

template <class T, std::size_t... I>
consteval bool braceInitializable(std::index_sequence<I...>) {
    return requires { T{((void)I, AnyValue{})...}; };
}

// Never defined: only its members' addresses are taken, in constant expressions.
#if defined(__clang__)
#pragma clang diagnostic push
#pragma clang diagnostic ignored "-Wundefined-var-template"
#endif
template <class T>
extern const T fake_object;

// A member's address wrapped in a class: Clang (14) takes no pointer to a subobject as a template argument itself.
template <class M>
struct FieldPtr {
    const M* p;
};
template <class M>
consteval FieldPtr<M> fieldPtr(const M* p) {
    return {p};
}

// The member's name from the compiler's text of P: "[with auto P = FieldPtr<double>{(& fake_object<S>.S::name)};
// ...]" (GCC) or "[P = {&fake_object.name}]" (Clang): P's text ends at the first ';' or at the last ']', and the name
// is the identifier before its closing ')' and '}'.
template <auto P>
consteval std::string_view memberName() {
    std::string_view s = __PRETTY_FUNCTION__;
    s = s.substr(s.find("P = "));
    s = s.substr(0, s.find(';') != std::string_view::npos ? s.find(';') : s.rfind(']'));
    while (!s.empty() && (s.back() == ')' || s.back() == '}' || s.back() == ' ')) s.remove_suffix(1);
    std::size_t begin = s.size();
    auto ident = [](char c) {
        return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
    };
    while (begin > 0 && ident(s[begin - 1])) --begin;
    return s.substr(begin);
}

// clang-format off
#define RIFTLAB_B1 f0
#define RIFTLAB_B2 RIFTLAB_B1, f1
#define RIFTLAB_B3 RIFTLAB_B2, f2
#define RIFTLAB_B4 RIFTLAB_B3, f3
#define RIFTLAB_B5 RIFTLAB_B4, f4
#define RIFTLAB_B6 RIFTLAB_B5, f5
#define RIFTLAB_B7 RIFTLAB_B6, f6
#define RIFTLAB_B8 RIFTLAB_B7, f7
#define RIFTLAB_B9 RIFTLAB_B8, f8
#define RIFTLAB_B10 RIFTLAB_B9, f9
#define RIFTLAB_B11 RIFTLAB_B10, f10
#define RIFTLAB_B12 RIFTLAB_B11, f11
#define RIFTLAB_B13 RIFTLAB_B12, f12
#define RIFTLAB_B14 RIFTLAB_B13, f13
#define RIFTLAB_B15 RIFTLAB_B14, f14
#define RIFTLAB_B16 RIFTLAB_B15, f15
#define RIFTLAB_B17 RIFTLAB_B16, f16
#define RIFTLAB_B18 RIFTLAB_B17, f17
#define RIFTLAB_B19 RIFTLAB_B18, f18
#define RIFTLAB_B20 RIFTLAB_B19, f19
#define RIFTLAB_B21 RIFTLAB_B20, f20
#define RIFTLAB_B22 RIFTLAB_B21, f21
#define RIFTLAB_B23 RIFTLAB_B22, f22
#define RIFTLAB_B24 RIFTLAB_B23, f23
#define RIFTLAB_B25 RIFTLAB_B24, f24
#define RIFTLAB_B26 RIFTLAB_B25, f25
#define RIFTLAB_B27 RIFTLAB_B26, f26
#define RIFTLAB_B28 RIFTLAB_B27, f27
#define RIFTLAB_B29 RIFTLAB_B28, f28
#define RIFTLAB_B30 RIFTLAB_B29, f29
#define RIFTLAB_B31 RIFTLAB_B30, f30
#define RIFTLAB_B32 RIFTLAB_B31, f31
#define RIFTLAB_B33 RIFTLAB_B32, f32
#define RIFTLAB_B34 RIFTLAB_B33, f33
#define RIFTLAB_B35 RIFTLAB_B34, f34
#define RIFTLAB_B36 RIFTLAB_B35, f35
#define RIFTLAB_B37 RIFTLAB_B36, f36
#define RIFTLAB_B38 RIFTLAB_B37, f37
#define RIFTLAB_B39 RIFTLAB_B38, f38
#define RIFTLAB_B40 RIFTLAB_B39, f39
#define RIFTLAB_B41 RIFTLAB_B40, f40
#define RIFTLAB_B42 RIFTLAB_B41, f41
#define RIFTLAB_B43 RIFTLAB_B42, f42
#define RIFTLAB_B44 RIFTLAB_B43, f43
#define RIFTLAB_B45 RIFTLAB_B44, f44
#define RIFTLAB_B46 RIFTLAB_B45, f45
#define RIFTLAB_B47 RIFTLAB_B46, f46
#define RIFTLAB_B48 RIFTLAB_B47, f47
#define RIFTLAB_B49 RIFTLAB_B48, f48
#define RIFTLAB_B50 RIFTLAB_B49, f49
#define RIFTLAB_B51 RIFTLAB_B50, f50
#define RIFTLAB_B52 RIFTLAB_B51, f51
#define RIFTLAB_B53 RIFTLAB_B52, f52
#define RIFTLAB_B54 RIFTLAB_B53, f53
#define RIFTLAB_B55 RIFTLAB_B54, f54
#define RIFTLAB_B56 RIFTLAB_B55, f55
#define RIFTLAB_B57 RIFTLAB_B56, f56
#define RIFTLAB_B58 RIFTLAB_B57, f57
#define RIFTLAB_B59 RIFTLAB_B58, f58
#define RIFTLAB_B60 RIFTLAB_B59, f59
#define RIFTLAB_B61 RIFTLAB_B60, f60
#define RIFTLAB_B62 RIFTLAB_B61, f61
#define RIFTLAB_B63 RIFTLAB_B62, f62
#define RIFTLAB_B64 RIFTLAB_B63, f63
#define RIFTLAB_N1 memberName<fieldPtr(&f0)>()
#define RIFTLAB_N2 RIFTLAB_N1, memberName<fieldPtr(&f1)>()
#define RIFTLAB_N3 RIFTLAB_N2, memberName<fieldPtr(&f2)>()
#define RIFTLAB_N4 RIFTLAB_N3, memberName<fieldPtr(&f3)>()
#define RIFTLAB_N5 RIFTLAB_N4, memberName<fieldPtr(&f4)>()
#define RIFTLAB_N6 RIFTLAB_N5, memberName<fieldPtr(&f5)>()
#define RIFTLAB_N7 RIFTLAB_N6, memberName<fieldPtr(&f6)>()
#define RIFTLAB_N8 RIFTLAB_N7, memberName<fieldPtr(&f7)>()
#define RIFTLAB_N9 RIFTLAB_N8, memberName<fieldPtr(&f8)>()
#define RIFTLAB_N10 RIFTLAB_N9, memberName<fieldPtr(&f9)>()
#define RIFTLAB_N11 RIFTLAB_N10, memberName<fieldPtr(&f10)>()
#define RIFTLAB_N12 RIFTLAB_N11, memberName<fieldPtr(&f11)>()
#define RIFTLAB_N13 RIFTLAB_N12, memberName<fieldPtr(&f12)>()
#define RIFTLAB_N14 RIFTLAB_N13, memberName<fieldPtr(&f13)>()
#define RIFTLAB_N15 RIFTLAB_N14, memberName<fieldPtr(&f14)>()
#define RIFTLAB_N16 RIFTLAB_N15, memberName<fieldPtr(&f15)>()
#define RIFTLAB_N17 RIFTLAB_N16, memberName<fieldPtr(&f16)>()
#define RIFTLAB_N18 RIFTLAB_N17, memberName<fieldPtr(&f17)>()
#define RIFTLAB_N19 RIFTLAB_N18, memberName<fieldPtr(&f18)>()
#define RIFTLAB_N20 RIFTLAB_N19, memberName<fieldPtr(&f19)>()
#define RIFTLAB_N21 RIFTLAB_N20, memberName<fieldPtr(&f20)>()
#define RIFTLAB_N22 RIFTLAB_N21, memberName<fieldPtr(&f21)>()
#define RIFTLAB_N23 RIFTLAB_N22, memberName<fieldPtr(&f22)>()
#define RIFTLAB_N24 RIFTLAB_N23, memberName<fieldPtr(&f23)>()
#define RIFTLAB_N25 RIFTLAB_N24, memberName<fieldPtr(&f24)>()
#define RIFTLAB_N26 RIFTLAB_N25, memberName<fieldPtr(&f25)>()
#define RIFTLAB_N27 RIFTLAB_N26, memberName<fieldPtr(&f26)>()
#define RIFTLAB_N28 RIFTLAB_N27, memberName<fieldPtr(&f27)>()
#define RIFTLAB_N29 RIFTLAB_N28, memberName<fieldPtr(&f28)>()
#define RIFTLAB_N30 RIFTLAB_N29, memberName<fieldPtr(&f29)>()
#define RIFTLAB_N31 RIFTLAB_N30, memberName<fieldPtr(&f30)>()
#define RIFTLAB_N32 RIFTLAB_N31, memberName<fieldPtr(&f31)>()
#define RIFTLAB_N33 RIFTLAB_N32, memberName<fieldPtr(&f32)>()
#define RIFTLAB_N34 RIFTLAB_N33, memberName<fieldPtr(&f33)>()
#define RIFTLAB_N35 RIFTLAB_N34, memberName<fieldPtr(&f34)>()
#define RIFTLAB_N36 RIFTLAB_N35, memberName<fieldPtr(&f35)>()
#define RIFTLAB_N37 RIFTLAB_N36, memberName<fieldPtr(&f36)>()
#define RIFTLAB_N38 RIFTLAB_N37, memberName<fieldPtr(&f37)>()
#define RIFTLAB_N39 RIFTLAB_N38, memberName<fieldPtr(&f38)>()
#define RIFTLAB_N40 RIFTLAB_N39, memberName<fieldPtr(&f39)>()
#define RIFTLAB_N41 RIFTLAB_N40, memberName<fieldPtr(&f40)>()
#define RIFTLAB_N42 RIFTLAB_N41, memberName<fieldPtr(&f41)>()
#define RIFTLAB_N43 RIFTLAB_N42, memberName<fieldPtr(&f42)>()
#define RIFTLAB_N44 RIFTLAB_N43, memberName<fieldPtr(&f43)>()
#define RIFTLAB_N45 RIFTLAB_N44, memberName<fieldPtr(&f44)>()
#define RIFTLAB_N46 RIFTLAB_N45, memberName<fieldPtr(&f45)>()
#define RIFTLAB_N47 RIFTLAB_N46, memberName<fieldPtr(&f46)>()
#define RIFTLAB_N48 RIFTLAB_N47, memberName<fieldPtr(&f47)>()
#define RIFTLAB_N49 RIFTLAB_N48, memberName<fieldPtr(&f48)>()
#define RIFTLAB_N50 RIFTLAB_N49, memberName<fieldPtr(&f49)>()
#define RIFTLAB_N51 RIFTLAB_N50, memberName<fieldPtr(&f50)>()
#define RIFTLAB_N52 RIFTLAB_N51, memberName<fieldPtr(&f51)>()
#define RIFTLAB_N53 RIFTLAB_N52, memberName<fieldPtr(&f52)>()
#define RIFTLAB_N54 RIFTLAB_N53, memberName<fieldPtr(&f53)>()
#define RIFTLAB_N55 RIFTLAB_N54, memberName<fieldPtr(&f54)>()
#define RIFTLAB_N56 RIFTLAB_N55, memberName<fieldPtr(&f55)>()
#define RIFTLAB_N57 RIFTLAB_N56, memberName<fieldPtr(&f56)>()
#define RIFTLAB_N58 RIFTLAB_N57, memberName<fieldPtr(&f57)>()
#define RIFTLAB_N59 RIFTLAB_N58, memberName<fieldPtr(&f58)>()
#define RIFTLAB_N60 RIFTLAB_N59, memberName<fieldPtr(&f59)>()
#define RIFTLAB_N61 RIFTLAB_N60, memberName<fieldPtr(&f60)>()
#define RIFTLAB_N62 RIFTLAB_N61, memberName<fieldPtr(&f61)>()
#define RIFTLAB_N63 RIFTLAB_N62, memberName<fieldPtr(&f62)>()
#define RIFTLAB_N64 RIFTLAB_N63, memberName<fieldPtr(&f63)>()
// clang-format on

inline constexpr std::size_t kMaxFields = 64;

}  // namespace aggregate_detail

template <class T, std::size_t N = 0>
consteval std::size_t fieldCount() {
    if constexpr (N > aggregate_detail::kMaxFields ||
                  !aggregate_detail::braceInitializable<T>(std::make_index_sequence<N + 1>{})) {
        return N;
    } else {
        return fieldCount<T, N + 1>();
    }
}

#define RIFTLAB_CASE(K)                                          \
    if constexpr (N == K) {                                      \
        auto& [RIFTLAB_B##K] = aggregate_detail::fake_object<T>; \
        return std::array<std::string_view, K>{RIFTLAB_N##K};    \
    } else

// The names of T's members in declaration order.
template <class T>
consteval auto fieldNames() {
    using aggregate_detail::fieldPtr;
    using aggregate_detail::memberName;
    constexpr std::size_t N = fieldCount<T>();
    static_assert(N >= 1 && N <= aggregate_detail::kMaxFields, "fieldNames: 1 to 64 members supported");
    // clang-format off
    RIFTLAB_CASE(1) RIFTLAB_CASE(2) RIFTLAB_CASE(3) RIFTLAB_CASE(4) RIFTLAB_CASE(5) RIFTLAB_CASE(6) RIFTLAB_CASE(7) RIFTLAB_CASE(8)
    RIFTLAB_CASE(9) RIFTLAB_CASE(10) RIFTLAB_CASE(11) RIFTLAB_CASE(12) RIFTLAB_CASE(13) RIFTLAB_CASE(14) RIFTLAB_CASE(15) RIFTLAB_CASE(16)
    RIFTLAB_CASE(17) RIFTLAB_CASE(18) RIFTLAB_CASE(19) RIFTLAB_CASE(20) RIFTLAB_CASE(21) RIFTLAB_CASE(22) RIFTLAB_CASE(23) RIFTLAB_CASE(24)
    RIFTLAB_CASE(25) RIFTLAB_CASE(26) RIFTLAB_CASE(27) RIFTLAB_CASE(28) RIFTLAB_CASE(29) RIFTLAB_CASE(30) RIFTLAB_CASE(31) RIFTLAB_CASE(32)
    RIFTLAB_CASE(33) RIFTLAB_CASE(34) RIFTLAB_CASE(35) RIFTLAB_CASE(36) RIFTLAB_CASE(37) RIFTLAB_CASE(38) RIFTLAB_CASE(39) RIFTLAB_CASE(40)
    RIFTLAB_CASE(41) RIFTLAB_CASE(42) RIFTLAB_CASE(43) RIFTLAB_CASE(44) RIFTLAB_CASE(45) RIFTLAB_CASE(46) RIFTLAB_CASE(47) RIFTLAB_CASE(48)
    RIFTLAB_CASE(49) RIFTLAB_CASE(50) RIFTLAB_CASE(51) RIFTLAB_CASE(52) RIFTLAB_CASE(53) RIFTLAB_CASE(54) RIFTLAB_CASE(55) RIFTLAB_CASE(56)
    RIFTLAB_CASE(57) RIFTLAB_CASE(58) RIFTLAB_CASE(59) RIFTLAB_CASE(60) RIFTLAB_CASE(61) RIFTLAB_CASE(62) RIFTLAB_CASE(63) RIFTLAB_CASE(64)
    { return std::array<std::string_view, 0>{}; }
    // clang-format on
}

#undef RIFTLAB_CASE
#if defined(__clang__)
#pragma clang diagnostic pop
#endif

}  // namespace riftlab::test
