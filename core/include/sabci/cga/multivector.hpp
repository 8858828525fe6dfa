#pragma once
// Conformal geometric algebra G(4,1) (paper section 2.1), with compile-time blade sparsity.
//
// Basis: e1, e2, e3 (Euclidean) and the paper's null vectors e0 (origin) and e∞ (infinity),
// e0² = e∞² = 0, e0·e∞ = -1. A blade is a bit set over {e1, e2, e3, e0, e∞} (bit 0 = e1,
// bit 3 = e0, bit 4 = e∞); a multivector type Mv<M> stores exactly the blades whose bits are
// set in the 32-bit mask M. Products are expanded at compile time: for each pair of blades
// the product table (derived once, at compile time, through the orthonormal basis
// e+ = ½e∞ - e0, e- = ½e∞ + e0) lists the blades it lands on with exact coefficients, and a
// product of two typed multivectors evaluates only the pairs whose result survives the
// product's grade selection. Nothing allocates. Working in the null basis directly keeps a
// point's e0 weight exact (1) however far the point is from the origin, which an
// orthonormal e+/e- representation would lose to cancellation of ½x² terms.
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <utility>

namespace sabci::cga {

using Mask = std::uint32_t;
using Blade = unsigned;  // 0..31

namespace blade {
constexpr int grade(Blade b) { return std::popcount(b); }
// Sign of reordering e_a e_b (each in canonical order) into canonical order.
constexpr int reorderSign(Blade a, Blade b) {
  int swaps = 0;
  for (a >>= 1; a != 0; a >>= 1) swaps += std::popcount(a & b);
  return (swaps & 1) ? -1 : 1;
}
constexpr Mask gradeMask(int g) {
  Mask m = 0;
  for (Blade b = 0; b < 32; ++b)
    if (grade(b) == g) m |= 1u << b;
  return m;
}
constexpr Blade nthBlade(Mask m, int n) {
  for (Blade b = 0; b < 32; ++b)
    if ((m >> b) & 1u) {
      if (n == 0) return b;
      --n;
    }
  return 32;
}

// A short linear combination of blades with exact (dyadic) coefficients.
struct Terms {
  std::array<Blade, 8> blade{};
  std::array<double, 8> coef{};
  int n = 0;
  constexpr void add(Blade b, double c) {
    for (int i = 0; i < n; ++i)
      if (blade[i] == b) {
        coef[i] += c;
        return;
      }
    blade[n] = b;
    coef[n] = c;
    ++n;
  }
  constexpr Terms pruned() const {
    Terms t;
    for (int i = 0; i < n; ++i)
      if (coef[i] != 0.0) t.add(blade[i], coef[i]);
    return t;
  }
};

constexpr Blade kE0Bit = 8, kEInfBit = 16, kNullBits = 24;

// Null-basis blade -> orthonormal blades (bit 3 = e+, bit 4 = e-, e+² = 1, e-² = -1):
// E∧e0 = ½E∧e- - ½E∧e+, E∧e∞ = E∧e+ + E∧e-, E∧e0∧e∞ = -E∧e+∧e-.
constexpr Terms toOrthonormal(Blade b) {
  Terms t;
  const Blade e = b & ~kNullBits;
  switch (b & kNullBits) {
    case 0: t.add(b, 1.0); break;
    case kE0Bit: t.add(e | kEInfBit, 0.5), t.add(e | kE0Bit, -0.5); break;
    case kEInfBit: t.add(e | kE0Bit, 1.0), t.add(e | kEInfBit, 1.0); break;
    default: t.add(e | kNullBits, -1.0); break;
  }
  return t;
}
// Orthonormal blade -> null basis: e+ = ½e∞ - e0, e- = ½e∞ + e0, e+∧e- = -e0∧e∞.
constexpr void addFromOrthonormal(Terms& out, Blade b, double c) {
  const Blade e = b & ~kNullBits;
  switch (b & kNullBits) {
    case 0: out.add(b, c); break;
    case kE0Bit: out.add(e | kEInfBit, 0.5 * c), out.add(e | kE0Bit, -c); break;
    case kEInfBit: out.add(e | kEInfBit, 0.5 * c), out.add(e | kE0Bit, c); break;
    default: out.add(e | kNullBits, -c); break;
  }
}
// Geometric product of orthonormal blades: sign * e_(a xor b).
constexpr int orthoSign(Blade a, Blade b) {
  int s = reorderSign(a, b);
  if ((a & b & kEInfBit) != 0) s = -s;  // e-² = -1
  return s;
}
// Geometric product of two null-basis blades, as null-basis blades.
constexpr Terms product(Blade a, Blade b) {
  const Terms ta = toOrthonormal(a), tb = toOrthonormal(b);
  Terms ortho;
  for (int i = 0; i < ta.n; ++i)
    for (int j = 0; j < tb.n; ++j)
      ortho.add(ta.blade[i] ^ tb.blade[j], ta.coef[i] * tb.coef[j] * orthoSign(ta.blade[i], tb.blade[j]));
  Terms out;
  for (int i = 0; i < ortho.n; ++i)
    if (ortho.coef[i] != 0.0) addFromOrthonormal(out, ortho.blade[i], ortho.coef[i]);
  return out.pruned();
}

struct ProductTable {
  std::array<std::array<Terms, 32>, 32> t{};
};
constexpr ProductTable makeTable() {
  ProductTable pt;
  for (Blade a = 0; a < 32; ++a)
    for (Blade b = 0; b < 32; ++b) pt.t[a][b] = product(a, b);
  return pt;
}
inline constexpr ProductTable kTable = makeTable();
}  // namespace blade

constexpr Mask kScalar = 1u;
constexpr Mask kVector = blade::gradeMask(1);
constexpr Mask kBivector = blade::gradeMask(2);
constexpr Mask kTrivector = blade::gradeMask(3);
constexpr Mask kQuadvector = blade::gradeMask(4);
constexpr Mask kPseudo = blade::gradeMask(5);
constexpr Mask kEuclidVector = (1u << 1) | (1u << 2) | (1u << 4);  // e1, e2, e3
constexpr Mask kFull = 0xFFFFFFFFu;

template <Mask M>
struct Mv {
  static constexpr Mask kMask = M;
  static constexpr int kSize = std::popcount(M);
  std::array<double, kSize> c{};

  static constexpr bool has(Blade b) { return b < 32 && ((M >> b) & 1u) != 0; }
  static constexpr int indexOf(Blade b) { return std::popcount(M & ((1u << b) - 1u)); }
  static constexpr Blade bladeAt(int i) { return blade::nthBlade(M, i); }

  template <Blade B>
  constexpr double get() const {
    if constexpr (has(B)) return c[indexOf(B)];
    else return 0.0;
  }
  // Runtime read of any blade (0 if this type cannot hold it).
  constexpr double operator[](Blade b) const { return has(b) ? c[indexOf(b)] : 0.0; }
  template <Mask N>
  constexpr Mv<N> as() const {  // restrict or widen to mask N (unrolled at compile time)
    Mv<N> r{};
    [&]<int... I>(std::integer_sequence<int, I...>) {
      ((Mv<N>::has(bladeAt(I)) ? void(r.c[Mv<N>::indexOf(bladeAt(I)) % (Mv<N>::kSize ? Mv<N>::kSize : 1)] = c[I])
                               : void()),
       ...);
    }(std::make_integer_sequence<int, kSize>{});
    return r;
  }
};

using Scalar = Mv<kScalar>;
using Vector = Mv<kVector>;
using Bivector = Mv<kBivector>;
using Trivector = Mv<kTrivector>;
using Quadvector = Mv<kQuadvector>;
using Multivector = Mv<kFull>;

// ---- products -------------------------------------------------------------------------------
// Every product is the geometric product with a grade selection on each resulting blade:
// A ∧ B = <AB>_(r+s), A ⌋ B = <AB>_(s-r), A ⌊ B = <AB>_(r-s), A · B = <AB>_|r-s|.
namespace detail {

struct Geometric {
  static constexpr bool keep(int, int, int) { return true; }
};
struct Outer {
  static constexpr bool keep(int ga, int gb, int g) { return g == ga + gb; }
};
struct LeftContraction {
  static constexpr bool keep(int ga, int gb, int g) { return ga <= gb && g == gb - ga; }
};
struct RightContraction {
  static constexpr bool keep(int ga, int gb, int g) { return ga >= gb && g == ga - gb; }
};
struct Inner {  // Hestenes inner product (the paper's "·")
  static constexpr bool keep(int ga, int gb, int g) { return g == (ga > gb ? ga - gb : gb - ga); }
};
struct ScalarPart {
  static constexpr bool keep(int, int, int g) { return g == 0; }
};
template <int G>
struct GradeOf {
  static constexpr bool keep(int, int, int g) { return g == G; }
};

template <class Op>
constexpr Mask productMask(Mask A, Mask B) {
  Mask r = 0;
  for (Blade a = 0; a < 32; ++a)
    if ((A >> a) & 1u)
      for (Blade b = 0; b < 32; ++b)
        if ((B >> b) & 1u) {
          const blade::Terms& t = blade::kTable.t[a][b];
          for (int k = 0; k < t.n; ++k)
            if (Op::keep(blade::grade(a), blade::grade(b), blade::grade(t.blade[k]))) r |= 1u << t.blade[k];
        }
  return r;
}

template <class Op, Mask A, Mask B, Mask R, int I, int J, int K>
constexpr void termPart(const Mv<A>& x, const Mv<B>& y, Mv<R>& r) {
  constexpr Blade a = Mv<A>::bladeAt(I);
  constexpr Blade b = Mv<B>::bladeAt(J);
  constexpr const blade::Terms& t = blade::kTable.t[a][b];
  if constexpr (K < t.n) {
    if constexpr (Op::keep(blade::grade(a), blade::grade(b), blade::grade(t.blade[K]))) {
      constexpr int k = Mv<R>::indexOf(t.blade[K]);
      constexpr double c = t.coef[K];
      if constexpr (c == 1.0) r.c[k] += x.c[I] * y.c[J];
      else if constexpr (c == -1.0) r.c[k] -= x.c[I] * y.c[J];
      else r.c[k] += c * (x.c[I] * y.c[J]);
    }
  }
}

template <class Op, Mask A, Mask B, Mask R, int I, int J>
constexpr void term(const Mv<A>& x, const Mv<B>& y, Mv<R>& r) {
  [&]<int... K>(std::integer_sequence<int, K...>) {
    (termPart<Op, A, B, R, I, J, K>(x, y, r), ...);
  }(std::make_integer_sequence<int, 8>{});
}

template <class Op, Mask A, Mask B, Mask R, int I>
constexpr void row(const Mv<A>& x, const Mv<B>& y, Mv<R>& r) {
  [&]<int... J>(std::integer_sequence<int, J...>) {
    (term<Op, A, B, R, I, J>(x, y, r), ...);
  }(std::make_integer_sequence<int, Mv<B>::kSize>{});
}

template <class Op, Mask A, Mask B>
constexpr auto product(const Mv<A>& x, const Mv<B>& y) {
  constexpr Mask R = productMask<Op>(A, B);
  Mv<R> r{};
  [&]<int... I>(std::integer_sequence<int, I...>) {
    (row<Op, A, B, R, I>(x, y, r), ...);
  }(std::make_integer_sequence<int, Mv<A>::kSize>{});
  return r;
}

}  // namespace detail

template <Mask A, Mask B>
constexpr auto gp(const Mv<A>& a, const Mv<B>& b) { return detail::product<detail::Geometric>(a, b); }
template <Mask A, Mask B>
constexpr auto wedge(const Mv<A>& a, const Mv<B>& b) { return detail::product<detail::Outer>(a, b); }
template <Mask A, Mask B>
constexpr auto lc(const Mv<A>& a, const Mv<B>& b) { return detail::product<detail::LeftContraction>(a, b); }
template <Mask A, Mask B>
constexpr auto rc(const Mv<A>& a, const Mv<B>& b) { return detail::product<detail::RightContraction>(a, b); }
template <Mask A, Mask B>
constexpr auto inner(const Mv<A>& a, const Mv<B>& b) { return detail::product<detail::Inner>(a, b); }
template <Mask A, Mask B>
constexpr double scalarProduct(const Mv<A>& a, const Mv<B>& b) {
  return detail::product<detail::ScalarPart>(a, b).template get<0>();
}
// <a b>_G computed directly: only the terms that land in grade G are evaluated.
template <int G, Mask A, Mask B>
constexpr auto gpGrade(const Mv<A>& a, const Mv<B>& b) { return detail::product<detail::GradeOf<G>>(a, b); }

template <Mask A, Mask B>
constexpr auto operator*(const Mv<A>& a, const Mv<B>& b) { return gp(a, b); }
template <Mask A, Mask B>
constexpr auto operator^(const Mv<A>& a, const Mv<B>& b) { return wedge(a, b); }

// ---- linear operations ----------------------------------------------------------------------
namespace detail {
template <Mask A, Mask B, int Sign>
constexpr Mv<A | B> addScaled(const Mv<A>& a, const Mv<B>& b) {
  Mv<A | B> r = a.template as<A | B>();
  [&]<int... I>(std::integer_sequence<int, I...>) {
    ((r.c[Mv<A | B>::indexOf(Mv<B>::bladeAt(I))] += Sign * b.c[I]), ...);
  }(std::make_integer_sequence<int, Mv<B>::kSize>{});
  return r;
}
}  // namespace detail

template <Mask A, Mask B>
constexpr Mv<A | B> operator+(const Mv<A>& a, const Mv<B>& b) { return detail::addScaled<A, B, 1>(a, b); }
template <Mask A, Mask B>
constexpr Mv<A | B> operator-(const Mv<A>& a, const Mv<B>& b) { return detail::addScaled<A, B, -1>(a, b); }
template <Mask A>
constexpr Mv<A> operator*(double s, Mv<A> a) {
  for (auto& v : a.c) v *= s;
  return a;
}
template <Mask A>
constexpr Mv<A> operator*(Mv<A> a, double s) { return s * a; }
template <Mask A>
constexpr Mv<A> operator/(Mv<A> a, double s) { return (1.0 / s) * a; }
template <Mask A>
constexpr Mv<A> operator-(Mv<A> a) { return -1.0 * a; }

template <Mask A>
constexpr Mv<A> reverse(Mv<A> a) {  // ~A: grades 2 and 3 change sign
  [&]<int... I>(std::integer_sequence<int, I...>) {
    ((a.c[I] = (blade::grade(Mv<A>::bladeAt(I)) % 4 >= 2) ? -a.c[I] : a.c[I]), ...);
  }(std::make_integer_sequence<int, Mv<A>::kSize>{});
  return a;
}

template <int G, Mask A>
constexpr auto grade(const Mv<A>& a) { return a.template as<A & blade::gradeMask(G)>(); }

// ---- basis and constants --------------------------------------------------------------------
constexpr Mv<1u << 1> e1{{1.0}};
constexpr Mv<1u << 2> e2{{1.0}};
constexpr Mv<1u << 4> e3{{1.0}};
constexpr Mv<1u << 8> e0{{1.0}};
constexpr Mv<1u << 16> eInf{{1.0}};
constexpr Mv<(1u << 8) | (1u << 16)> ePlus{{-1.0, 0.5}};  // e+ = ½e∞ - e0, e+² = 1
constexpr Mv<(1u << 8) | (1u << 16)> eMinus{{1.0, 0.5}};  // e- = ½e∞ + e0, e-² = -1
// Eq. (2): I_c^-1 = e0 ∧ e3 ∧ e2 ∧ e1 ∧ e∞. (The paper writes it as a product; since e0 and e∞
// are not orthogonal it is the blade, i.e. the outer product.) Reordered it is
// +e1∧e2∧e3∧e0∧e∞, and I_c = e0∧e1∧e2∧e3∧e∞ = -e1∧e2∧e3∧e0∧e∞, with I_c I_c^-1 = 1.
constexpr Mv<1u << 31> kPseudoscalarInverse{{1.0}};
constexpr Mv<1u << 31> kPseudoscalar{{-1.0}};

// Eq. (2): A* = A I_c^-1.
template <Mask A>
constexpr auto dual(const Mv<A>& a) { return gp(a, kPseudoscalarInverse); }
// Inverse of dual: A = A* I_c.
template <Mask A>
constexpr auto undual(const Mv<A>& a) { return gp(a, kPseudoscalar); }

// Squared norm <A ~A>_0 (may be negative for non-Euclidean blades) and norm sqrt|.|.
template <Mask A>
constexpr double normSquared(const Mv<A>& a) { return scalarProduct(a, reverse(a)); }
template <Mask A>
inline double norm(const Mv<A>& a) { return std::sqrt(std::abs(normSquared(a))); }

// Inverse of a versor/blade A: ~A / <A ~A>_0.
template <Mask A>
constexpr Mv<A> inverse(const Mv<A>& a) { return reverse(a) / normSquared(a); }

template <Mask A>
constexpr double maxAbs(const Mv<A>& a) {
  double m = 0;
  for (double v : a.c) m = std::max(m, v < 0 ? -v : v);
  return m;
}

}  // namespace sabci::cga
