#include "render/rasterizer.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define DEEPCAP_RASTER_AVX2 1
#endif

#include "core/error.h"

namespace deepcap {
namespace {

constexpr double kSubpixel = 256.0;              // fixed point: 1/256 px
constexpr double kMaxPixelCoordinate = 1 << 20;  // keeps every product below 2^60
constexpr float kInfinity = std::numeric_limits<float>::infinity();

// Exact x bound of one edge along the rows: f = floor(R(y) / d) with R(y + 1) = R(y) + q d + r,
// carried with its remainder (a Bresenham-style walk: integer adds only, no rounding, and no
// branch, as the carry is unpredictable).
struct EdgeWalk {
  int64_t f, rem, q, r, d;
  void Step() {
    f += q;
    rem += r;
    const int64_t carry = -static_cast<int64_t>(rem >= d);  // all ones or zero
    f -= carry;
    rem -= d & carry;
  }
};

// One triangle prepared for scan conversion. Edge k runs from vertex k+1 to vertex k+2 (mod 3),
// so E_k is proportional to the barycentric weight of vertex k. The triangle is oriented so
// that E_k > 0 inside; E_k(x, y) = step_x[k] * x + step_y[k] * y + offset[k] at pixel (x, y),
// exact in integers. Pixels on an edge that is not a top or left edge need E_k >= 1 (the
// top-left rule). Each non-horizontal edge bounds the rows' spans from the left (`lower`) or
// the right (`upper`); horizontal edges only limit the rows.
struct Triangle {
  int64_t step_x[3], step_y[3], offset[3];
  int64_t area2;                       // = E_k at vertex k
  int order[3];                        // the face corner of each oriented vertex
  int x_begin, x_end, y_begin, y_end;  // bounding box clipped to the image, half-open
  EdgeWalk lower[3], upper[3];         // lower: x >= -f; upper: x <= f
  int num_lower, num_upper;            // (1, 2), (2, 1) or, with a horizontal edge, (1, 1)
};

int64_t FloorDiv(int64_t a, int64_t b) {  // b > 0
  const int64_t q = a / b;
  return (a % b != 0 && a < 0) ? q - 1 : q;
}
int64_t CeilDiv(int64_t a, int64_t b) { return -FloorDiv(-a, b); }

// Round half away from zero; |x| is small enough (checked by the caller) for the conversion.
int64_t RoundToInt64(double x) { return static_cast<int64_t>(x < 0 ? x - 0.5 : x + 0.5); }

// floor(a / b) for b > 0 without an integer division: the double quotient is within a unit for
// the magnitudes here (|a| < 2^60, b >= 256), and the remainder fixes it.
void FloorDivMod(int64_t a, int64_t b, int64_t* quotient, int64_t* remainder) {
  // Truncation may be one off for negative quotients; the loops below settle it.
  int64_t q = static_cast<int64_t>(static_cast<double>(a) / static_cast<double>(b));
  int64_t r = a - q * b;
  while (r < 0) r += b, --q;
  while (r >= b) r -= b, ++q;
  *quotient = q;
  *remainder = r;
}

EdgeWalk StartWalk(int64_t value, int64_t row_step, int64_t d) {
  EdgeWalk w;
  w.d = d;
  FloorDivMod(value, d, &w.f, &w.rem);
  FloorDivMod(row_step, d, &w.q, &w.r);
  return w;
}

// False when the triangle is degenerate, covers no pixel centre of the image or is not
// representable.
bool SetUpTriangle(const Eigen::Vector2d& p0, const Eigen::Vector2d& p1, const Eigen::Vector2d& p2,
                   int width, int height, Triangle* t) {
  const Eigen::Vector2d* p[3] = {&p0, &p1, &p2};
  int64_t vx[3], vy[3];
  for (int k = 0; k < 3; ++k) {
    const double x = (*p[k])[0], y = (*p[k])[1];
    // Written so that NaN fails too.
    if (!(std::abs(x) < kMaxPixelCoordinate && std::abs(y) < kMaxPixelCoordinate)) return false;
    vx[k] = RoundToInt64(x * kSubpixel);
    vy[k] = RoundToInt64(y * kSubpixel);
  }
  const int64_t s = static_cast<int64_t>(kSubpixel);
  const int64_t min_x = std::min({vx[0], vx[1], vx[2]}), max_x = std::max({vx[0], vx[1], vx[2]});
  const int64_t min_y = std::min({vy[0], vy[1], vy[2]}), max_y = std::max({vy[0], vy[1], vy[2]});
  int64_t x_begin = std::max<int64_t>(0, CeilDiv(min_x, s));
  int64_t x_end = std::min<int64_t>(width, FloorDiv(max_x, s) + 1);
  int64_t y_begin = std::max<int64_t>(0, CeilDiv(min_y, s));
  int64_t y_end = std::min<int64_t>(height, FloorDiv(max_y, s) + 1);
  if (x_begin >= x_end || y_begin >= y_end) return false;
  int64_t area2 = (vx[1] - vx[0]) * (vy[2] - vy[0]) - (vy[1] - vy[0]) * (vx[2] - vx[0]);
  if (area2 == 0) return false;
  t->order[0] = 0;
  t->order[1] = 1;
  t->order[2] = 2;
  if (area2 < 0) {
    std::swap(vx[1], vx[2]);
    std::swap(vy[1], vy[2]);
    std::swap(t->order[1], t->order[2]);
    area2 = -area2;
  }
  t->area2 = area2;
  int64_t bias[3];
  for (int k = 0; k < 3; ++k) {
    const int a = (k + 1) % 3, b = (k + 2) % 3;
    const int64_t dx = vx[b] - vx[a], dy = vy[b] - vy[a];
    // E = dx * (Y - ay) - dy * (X - ax) with X = s x, Y = s y.
    t->step_x[k] = -dy * s;
    t->step_y[k] = dx * s;
    t->offset[k] = dy * vx[a] - dx * vy[a];
    const bool top_left = dy < 0 || (dy == 0 && dx > 0);
    bias[k] = top_left ? 0 : 1;
    if (dy == 0) {  // E = step_y y + offset >= bias limits the rows (step_y != 0 here)
      const int64_t value = t->offset[k] - bias[k];
      if (t->step_y[k] > 0) {
        y_begin = std::max(y_begin, CeilDiv(-value, t->step_y[k]));
      } else {
        y_end = std::min(y_end, FloorDiv(value, -t->step_y[k]) + 1);
      }
    }
  }
  if (y_begin >= y_end) return false;
  int num_lower = 0, num_upper = 0;
  for (int k = 0; k < 3; ++k) {
    if (t->step_x[k] == 0) continue;
    // Covered when R + step_x x >= 0 with R = step_y y + offset - bias. A triangle has at most
    // two edges of each kind.
    const int64_t row = t->step_y[k] * y_begin + t->offset[k] - bias[k];
    if (t->step_x[k] > 0) {  // x >= ceil(-R / step_x) = -floor(R / step_x)
      t->lower[num_lower++] = StartWalk(row, t->step_y[k], t->step_x[k]);
    } else {  // x <= floor(R / -step_x)
      t->upper[num_upper++] = StartWalk(row, t->step_y[k], -t->step_x[k]);
    }
  }
  t->num_lower = num_lower;
  t->num_upper = num_upper;
  t->x_begin = static_cast<int>(x_begin);
  t->x_end = static_cast<int>(x_end);
  t->y_begin = static_cast<int>(y_begin);
  t->y_end = static_cast<int>(y_end);
  return true;
}

// Calls span(y, x_first, x_last) for every row with covered pixels (exact), with the edge
// counts as template arguments so that the walks stay in registers.
template <int kLower, int kUpper, typename SpanFn>
void ScanRows(const Triangle& t, SpanFn& span) {
  EdgeWalk lower[kLower], upper[kUpper];
  for (int i = 0; i < kLower; ++i) lower[i] = t.lower[i];
  for (int i = 0; i < kUpper; ++i) upper[i] = t.upper[i];
  const int64_t x_first = t.x_begin, x_last = t.x_end - 1;
  for (int y = t.y_begin; y < t.y_end; ++y) {
    int64_t lo = x_first, hi = x_last;
    for (int i = 0; i < kLower; ++i) {
      lo = std::max(lo, -lower[i].f);
      lower[i].Step();
    }
    for (int i = 0; i < kUpper; ++i) {
      hi = std::min(hi, upper[i].f);
      upper[i].Step();
    }
    if (lo <= hi) span(y, static_cast<int>(lo), static_cast<int>(hi));
  }
}

template <typename SpanFn>
void ScanTriangle(const Triangle& t, SpanFn&& span) {
  if (t.num_lower == 1 && t.num_upper == 2) {
    ScanRows<1, 2>(t, span);
  } else if (t.num_lower == 2 && t.num_upper == 1) {
    ScanRows<2, 1>(t, span);
  } else if (t.num_lower == 1 && t.num_upper == 1) {
    ScanRows<1, 1>(t, span);
  }  // anything else has no interior
}

// Short spans are the common case (small triangles): two overlapping stores of a power-of-two
// width beat a loop or a memset call.
inline void FillSpan(uchar* row, int x0, int x1) {
  uchar* p = row + x0;
  const size_t n = static_cast<size_t>(x1 - x0 + 1);
  const uint64_t ones = ~uint64_t{0};
  if (n >= 16) {
    std::memset(p, 255, n);
  } else if (n >= 8) {
    std::memcpy(p, &ones, 8);
    std::memcpy(p + n - 8, &ones, 8);
  } else if (n >= 4) {
    std::memcpy(p, &ones, 4);
    std::memcpy(p + n - 4, &ones, 4);
  } else if (n >= 2) {
    std::memcpy(p, &ones, 2);
    std::memcpy(p + n - 2, &ones, 2);
  } else {
    *p = 255;
  }
}

// CoverageBox's small triangles: vertex extents below 64 px and at most 16 pixel centres per row.
// In coordinates relative to the triangle's first pixel centre every edge function value over its
// rows (and a 16-pixel block, and one row past the last) stays below 2^30, so int32 is exact.
constexpr int32_t kNotDrawable = std::numeric_limits<int32_t>::min();
constexpr int32_t kSmallExtent = 1 << 14;  // 64 px in 1/256 px
constexpr int kMaxBlock = 16;

// ORs 255 into the pixels of `rows` rows of `width` pixels (4, 8 or 16) whose biased edge values
// E_k - bias_k are all >= 0; e[k] is E_k - bias_k at the block's first pixel, stepping by sx[k]
// along the row and sy[k] down. Pixels past the triangle's box fail the test (the triangle lies
// within its vertices' box), but the block may extend past the image (into CoverageBox's padding).
template <int kWidth>
void FillBlockRows(uchar* row, size_t stride, int rows, const int32_t* e, const int32_t* sx,
                   const int32_t* sy) {
#if defined(__SSE2__)
  constexpr int kQuarters = kWidth / 4;
  __m128i v[3][kQuarters], down[3];
  for (int k = 0; k < 3; ++k) {
    const int32_t s = sx[k];
    v[k][0] = _mm_set_epi32(e[k] + 3 * s, e[k] + 2 * s, e[k] + s, e[k]);
    for (int q = 1; q < kQuarters; ++q) v[k][q] = _mm_add_epi32(v[k][q - 1], _mm_set1_epi32(4 * s));
    down[k] = _mm_set1_epi32(sy[k]);
  }
  const __m128i minus_one = _mm_set1_epi32(-1);
  for (int r = 0; r < rows; ++r, row += stride) {
    // The sign bit of the OR is set when some edge value is negative; packing saturates, so the
    // signs survive the narrowing to bytes.
    __m128i m[kQuarters];
    for (int q = 0; q < kQuarters; ++q)
      m[q] = _mm_or_si128(_mm_or_si128(v[0][q], v[1][q]), v[2][q]);
    if constexpr (kWidth == 4) {
      const __m128i w = _mm_packs_epi32(m[0], m[0]);
      const __m128i inside = _mm_cmpgt_epi8(_mm_packs_epi16(w, w), minus_one);
      uint32_t old;
      std::memcpy(&old, row, 4);
      old |= static_cast<uint32_t>(_mm_cvtsi128_si32(inside));
      std::memcpy(row, &old, 4);
    } else if constexpr (kWidth == 8) {
      const __m128i w = _mm_packs_epi32(m[0], m[1]);
      const __m128i inside = _mm_cmpgt_epi8(_mm_packs_epi16(w, w), minus_one);
      __m128i* p = reinterpret_cast<__m128i*>(row);
      _mm_storel_epi64(p, _mm_or_si128(_mm_loadl_epi64(p), inside));
    } else {
      const __m128i w = _mm_packs_epi16(_mm_packs_epi32(m[0], m[1]), _mm_packs_epi32(m[2], m[3]));
      const __m128i inside = _mm_cmpgt_epi8(w, minus_one);
      __m128i* p = reinterpret_cast<__m128i*>(row);
      _mm_storeu_si128(p, _mm_or_si128(_mm_loadu_si128(p), inside));
    }
    for (int k = 0; k < 3; ++k)
      for (int q = 0; q < kQuarters; ++q) v[k][q] = _mm_add_epi32(v[k][q], down[k]);
  }
#else
  int32_t start[3] = {e[0], e[1], e[2]};
  for (int r = 0; r < rows; ++r, row += stride) {
    int32_t v[3] = {start[0], start[1], start[2]};
    for (int x = 0; x < kWidth; ++x) {
      if ((v[0] | v[1] | v[2]) >= 0) row[x] = 255;
      for (int k = 0; k < 3; ++k) v[k] += sx[k];
    }
    for (int k = 0; k < 3; ++k) start[k] += sy[k];
  }
#endif
}

#if defined(DEEPCAP_RASTER_AVX2)
// The same test with 8 lanes (AVX2, chosen at run time): the OR's sign bits as a bit mask,
// expanded to bytes by a table (little-endian, as on every x86: byte b of a word is pixel b).
struct ByteMasks {
  uint64_t of8[256];
  uint32_t of4[16];
  constexpr ByteMasks() : of8(), of4() {
    for (int m = 0; m < 256; ++m)
      for (int b = 0; b < 8; ++b)
        if (m & (1 << b)) of8[m] |= uint64_t{255} << (8 * b);
    for (int m = 0; m < 16; ++m)
      for (int b = 0; b < 4; ++b)
        if (m & (1 << b)) of4[m] |= uint32_t{255} << (8 * b);
  }
};
constexpr ByteMasks kByteMasks;

inline void OrBytes8(uchar* p, uint64_t bytes) {
  uint64_t old;
  std::memcpy(&old, p, 8);
  old |= bytes;
  std::memcpy(p, &old, 8);
}

inline void OrBytes4(uchar* p, uint32_t bytes) {
  uint32_t old;
  std::memcpy(&old, p, 4);
  old |= bytes;
  std::memcpy(p, &old, 4);
}

__attribute__((target("avx2"))) inline int InsideMask(__m256i a, __m256i b, __m256i c) {
  return ~_mm256_movemask_ps(_mm256_castsi256_ps(_mm256_or_si256(_mm256_or_si256(a, b), c))) & 0xFF;
}

// Width 4 takes two rows per vector (lanes 0-3 row r, 4-7 row r + 1): an odd count also tests
// the row past the last, which lies outside the triangle's box or in the frame (its pixels keep
// their values or hold 255), within the int32 bound.
template <int kWidth>
__attribute__((target("avx2"))) inline void FillRowsAvx2(uchar* row, size_t stride, int rows,
                                                         const int32_t* e, const int32_t* sx,
                                                         const int32_t* sy) {
  if constexpr (kWidth == 4) {
    const __m256i column = _mm256_setr_epi32(0, 1, 2, 3, 0, 1, 2, 3);
    const __m256i second = _mm256_setr_epi32(0, 0, 0, 0, 1, 1, 1, 1);
    __m256i v[3], down[3];
    for (int k = 0; k < 3; ++k) {
      v[k] =
          _mm256_add_epi32(_mm256_set1_epi32(e[k]),
                           _mm256_add_epi32(_mm256_mullo_epi32(column, _mm256_set1_epi32(sx[k])),
                                            _mm256_mullo_epi32(second, _mm256_set1_epi32(sy[k]))));
      down[k] = _mm256_set1_epi32(2 * sy[k]);
    }
    for (int r = 0; r < rows; r += 2, row += 2 * stride) {
      const int m = InsideMask(v[0], v[1], v[2]);
      OrBytes4(row, kByteMasks.of4[m & 15]);
      OrBytes4(row + stride, kByteMasks.of4[m >> 4]);
      for (int k = 0; k < 3; ++k) v[k] = _mm256_add_epi32(v[k], down[k]);
    }
  } else {
    constexpr int kVectors = kWidth / 8;
    const __m256i column = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
    __m256i v[kVectors][3], down[3];
    for (int k = 0; k < 3; ++k) {
      v[0][k] = _mm256_add_epi32(_mm256_set1_epi32(e[k]),
                                 _mm256_mullo_epi32(column, _mm256_set1_epi32(sx[k])));
      if constexpr (kVectors == 2)
        v[1][k] = _mm256_add_epi32(v[0][k], _mm256_set1_epi32(8 * sx[k]));
      down[k] = _mm256_set1_epi32(sy[k]);
    }
    for (int r = 0; r < rows; ++r, row += stride) {
      for (int q = 0; q < kVectors; ++q) {
        OrBytes8(row + 8 * q, kByteMasks.of8[InsideMask(v[q][0], v[q][1], v[q][2])]);
        for (int k = 0; k < 3; ++k) v[q][k] = _mm256_add_epi32(v[q][k], down[k]);
      }
    }
  }
}
#endif

// What CoverageBox's passes share: the snapped vertices and the framed buffer.
struct BoxTarget {
  const int32_t* snapped;  // x, y per vertex
  uchar* data;             // image pixel (x, y) at data[(y - y0 + 1) * stride + x - x0 + 1]
  size_t stride;
  int x0, y0;  // the box's corner
  int width, height;

  uchar* At(int x, int y) const {
    return data + static_cast<size_t>(y - y0 + 1) * stride + static_cast<size_t>(x - x0 + 1);
  }
};

// The first pixel row, the row count and the biased edge functions of a small triangle (one that
// the classification pass kept), as int32 relative to its first pixel centre: E_k as in
// SetUpTriangle minus the top-left bias.
struct SmallTriangle {
  uchar* row;
  int rows;
  int32_t e[3], sx[3], sy[3];
};

inline void SetUpSmall(const BoxTarget& target, const Eigen::Vector3i& f, SmallTriangle* t) {
  const int32_t* s = target.snapped;
  int32_t vx[3] = {s[2 * f[0]], s[2 * f[1]], s[2 * f[2]]};
  int32_t vy[3] = {s[2 * f[0] + 1], s[2 * f[1] + 1], s[2 * f[2] + 1]};
  const int32_t min_sx = std::min({vx[0], vx[1], vx[2]});
  const int32_t min_sy = std::min({vy[0], vy[1], vy[2]}), max_sy = std::max({vy[0], vy[1], vy[2]});
  const int x_begin = (std::max(min_sx, 0) + 255) >> 8;
  const int y_begin = (std::max(min_sy, 0) + 255) >> 8;
  const int y_end = std::min(target.height, (max_sy >> 8) + 1);
  const int32_t area2 = (vx[1] - vx[0]) * (vy[2] - vy[0]) - (vy[1] - vy[0]) * (vx[2] - vx[0]);
  // Orient counter-clockwise in the image (E_k > 0 inside), without a branch.
  const int32_t swap = -static_cast<int32_t>(area2 < 0);
  const int32_t dx12 = (vx[1] ^ vx[2]) & swap, dy12 = (vy[1] ^ vy[2]) & swap;
  vx[1] ^= dx12;
  vx[2] ^= dx12;
  vy[1] ^= dy12;
  vy[2] ^= dy12;
  const int32_t origin_x = x_begin * 256, origin_y = y_begin * 256;
  for (int k = 0; k < 3; ++k) {
    vx[k] -= origin_x;
    vy[k] -= origin_y;
  }
  for (int k = 0; k < 3; ++k) {
    const int a = (k + 1) % 3, b = (k + 2) % 3;
    const int32_t dx = vx[b] - vx[a], dy = vy[b] - vy[a];
    const int32_t top_left = (dy < 0) | ((dy == 0) & (dx > 0));
    t->e[k] = dy * vx[a] - dx * vy[a] - 1 + top_left;
    t->sx[k] = -dy * 256;
    t->sy[k] = dx * 256;
  }
  t->row = target.At(x_begin, y_begin);
  t->rows = y_end - y_begin;
}

template <int kWidth>
void DrawSmall(const BoxTarget& target, const Eigen::Vector3i* faces, const int* list, int count) {
  SmallTriangle t;
  for (int i = 0; i < count; ++i) {
    SetUpSmall(target, faces[list[i]], &t);
    FillBlockRows<kWidth>(t.row, target.stride, t.rows, t.e, t.sx, t.sy);
  }
}

#if defined(DEEPCAP_RASTER_AVX2)
template <int kWidth>
__attribute__((target("avx2"))) void DrawSmallAvx2(const BoxTarget& target,
                                                   const Eigen::Vector3i* faces, const int* list,
                                                   int count) {
  SmallTriangle t;
  for (int i = 0; i < count; ++i) {
    SetUpSmall(target, faces[list[i]], &t);
    FillRowsAvx2<kWidth>(t.row, target.stride, t.rows, t.e, t.sx, t.sy);
  }
}
#endif

using DrawSmallFn = void (*)(const BoxTarget&, const Eigen::Vector3i*, const int*, int);

// Small triangles of widths 4, 8 and 16, for this processor.
struct SmallDrawers {
  DrawSmallFn width[3];
};

std::atomic<bool> g_avx2_allowed{true};  // CoverageBox::AllowAvx2

SmallDrawers Drawers() {
#if defined(DEEPCAP_RASTER_AVX2)
  if (g_avx2_allowed.load(std::memory_order_relaxed) && __builtin_cpu_supports("avx2"))
    return {{DrawSmallAvx2<4>, DrawSmallAvx2<8>, DrawSmallAvx2<16>}};
#endif
  return {{DrawSmall<4>, DrawSmall<8>, DrawSmall<16>}};
}

cv::Vec3f SampleBilinear(const cv::Mat& image, double col, double row) {
  col = std::clamp(col, 0.0, image.cols - 1.0);
  row = std::clamp(row, 0.0, image.rows - 1.0);
  const int c0 = std::min(static_cast<int>(col), std::max(image.cols - 2, 0));
  const int r0 = std::min(static_cast<int>(row), std::max(image.rows - 2, 0));
  const int c1 = std::min(c0 + 1, image.cols - 1), r1 = std::min(r0 + 1, image.rows - 1);
  const float fc = static_cast<float>(col - c0), fr = static_cast<float>(row - r0);
  const cv::Vec3b* top = image.ptr<cv::Vec3b>(r0);
  const cv::Vec3b* bottom = image.ptr<cv::Vec3b>(r1);
  const cv::Vec3f a(top[c0]), b(top[c1]), c(bottom[c0]), d(bottom[c1]);
  return (a * (1 - fc) + b * fc) * (1 - fr) + (c * (1 - fc) + d * fc) * fr;
}

}  // namespace

void ProjectPoints(const Camera& camera, const std::vector<Eigen::Vector3d>& points_in_world,
                   std::vector<Eigen::Vector2d>* pixels) {
  ProjectPoints(camera, points_in_world, kDefaultNearMm, pixels, nullptr);
}

void ProjectPoints(const Camera& camera, const std::vector<Eigen::Vector3d>& points_in_world,
                   double near_mm, std::vector<Eigen::Vector2d>* pixels,
                   std::vector<double>* depth_mm) {
  const size_t n = points_in_world.size();
  pixels->resize(n);
  if (depth_mm != nullptr) depth_mm->resize(n);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d p = camera.cam_from_world * points_in_world[i];
    if (depth_mm != nullptr) (*depth_mm)[i] = p[2];
    (*pixels)[i] = p[2] > near_mm ? camera.ProjectFromCamera(p) : Eigen::Vector2d(nan, nan);
  }
}

void Rasterizer::RenderCoverage(const Camera& camera, const std::vector<Eigen::Vector3i>& faces,
                                const std::vector<Eigen::Vector2d>& projected, cv::Mat* coverage) {
  coverage->create(camera.height, camera.width, CV_8U);
  coverage->setTo(0);
  uchar* data = coverage->data;
  const size_t stride = coverage->step;
  Triangle t;
  for (const Eigen::Vector3i& f : faces) {
    if (!SetUpTriangle(projected[f[0]], projected[f[1]], projected[f[2]], camera.width,
                       camera.height, &t))
      continue;
    ScanTriangle(t, [&](int y, int x0, int x1) { FillSpan(data + y * stride, x0, x1); });
  }
}

void CoverageBox::Render(const Camera& camera, const std::vector<Eigen::Vector3i>& faces,
                         const std::vector<Eigen::Vector2d>& projected,
                         const ClosedSurface* surface) {
  if (surface != nullptr && surface->num_faces() != faces.size())
    throw Error("CoverageBox::Render: the ClosedSurface was built from other faces");
  const int width = width_ = camera.width, height = height_ = camera.height;
  // Snap once per vertex (RenderCoverage snaps per face corner, to the same values) and take the
  // box of the drawable vertices: every pixel a triangle covers and every vertex inside the image
  // is one of them.
  const size_t n = num_projected_ = projected.size();
  snapped_.resize(2 * n);
  double min_x = kMaxPixelCoordinate, max_x = -kMaxPixelCoordinate;
  double min_y = kMaxPixelCoordinate, max_y = -kMaxPixelCoordinate;
  bool all_drawable = true;
  for (size_t i = 0; i < n; ++i) {
    const double x = projected[i][0], y = projected[i][1];
    if (std::abs(x) < kMaxPixelCoordinate && std::abs(y) < kMaxPixelCoordinate) {  // NaN fails
      snapped_[2 * i] = static_cast<int32_t>(RoundToInt64(x * kSubpixel));
      snapped_[2 * i + 1] = static_cast<int32_t>(RoundToInt64(y * kSubpixel));
      min_x = std::min(min_x, x);
      max_x = std::max(max_x, x);
      min_y = std::min(min_y, y);
      max_y = std::max(max_y, y);
    } else {
      snapped_[2 * i] = snapped_[2 * i + 1] = kNotDrawable;
      all_drawable = false;
    }
  }
  box_ = cv::Rect();
  if (min_x <= max_x) {
    const int x0 = std::max(0, static_cast<int>(std::floor(min_x)) - 2);
    const int x1 = std::min(width - 1, static_cast<int>(std::ceil(max_x)) + 2);
    const int y0 = std::max(0, static_cast<int>(std::floor(min_y)) - 2);
    const int y1 = std::min(height - 1, static_cast<int>(std::ceil(max_y)) + 2);
    if (x0 <= x1 && y0 <= y1) box_ = cv::Rect(x0, y0, x1 - x0 + 1, y1 - y0 + 1);
  }
  // The buffer: the box, a one-pixel frame of 255 and, on the right, room for a block's overhang.
  const size_t framed_width = static_cast<size_t>(box_.width) + 2;
  const size_t framed_height = static_cast<size_t>(box_.height) + 2;
  stride_ = framed_width + kMaxBlock;
  // Room for the largest box of this image size once and for all: a body that comes closer to
  // the camera does not reallocate.
  buffer_.reserve((static_cast<size_t>(std::max(width, 0)) + 2 + kMaxBlock) *
                  (static_cast<size_t>(std::max(height, 0)) + 2));
  buffer_.resize(stride_ * framed_height);
  std::memset(buffer_.data(), 0, buffer_.size());
  FrameBuffer();
  used_contours_ = false;
  if (box_.empty()) return;
  if (surface != nullptr && surface->closed() && all_drawable) {
    used_contours_ = true;
    DrawContours(faces, projected, *surface);
  } else {
    DrawTriangles(faces, projected);
  }
}

void CoverageBox::FrameBuffer() {
  const size_t framed_width = static_cast<size_t>(box_.width) + 2;
  const size_t framed_height = static_cast<size_t>(box_.height) + 2;
  uchar* data = buffer_.data();
  std::memset(data, 255, framed_width);
  std::memset(data + (framed_height - 1) * stride_, 255, framed_width);
  for (size_t r = 1; r + 1 < framed_height; ++r) {
    data[r * stride_] = 255;
    data[r * stride_ + framed_width - 1] = 255;
  }
}

void CoverageBox::DrawTriangles(const std::vector<Eigen::Vector3i>& faces,
                                const std::vector<Eigen::Vector2d>& projected) {
  const int width = width_, height = height_;
  uchar* data = buffer_.data();
  // Pass 1, without a branch that depends on the triangle: the faces worth drawing, by kind (small
  // ones by the block width they need, then large ones), so that pass 2 does not branch on the
  // kind.
  const int num_faces = static_cast<int>(faces.size());
  lists_.resize(4 * static_cast<size_t>(num_faces));
  int* list[4];
  int count[4] = {0, 0, 0, 0};
  for (int k = 0; k < 4; ++k) list[k] = lists_.data() + k * static_cast<size_t>(num_faces);
  const int32_t* snapped = snapped_.data();
  for (int i = 0; i < num_faces; ++i) {
    const Eigen::Vector3i& f = faces[i];
    int32_t vx[3] = {snapped[2 * f[0]], snapped[2 * f[1]], snapped[2 * f[2]]};
    int32_t vy[3] = {snapped[2 * f[0] + 1], snapped[2 * f[1] + 1], snapped[2 * f[2] + 1]};
    const bool drawable =
        (vx[0] != kNotDrawable) & (vx[1] != kNotDrawable) & (vx[2] != kNotDrawable);
    for (int k = 0; k < 3; ++k) {  // keeps the arithmetic below defined; the face is dropped
      vx[k] = drawable ? vx[k] : 0;
      vy[k] = drawable ? vy[k] : 0;
    }
    const int32_t min_sx = std::min({vx[0], vx[1], vx[2]}),
                  max_sx = std::max({vx[0], vx[1], vx[2]});
    const int32_t min_sy = std::min({vy[0], vy[1], vy[2]}),
                  max_sy = std::max({vy[0], vy[1], vy[2]});
    // Pixel centres of the vertices' box: ceil and floor of a division by 256, clipped (an
    // arithmetic shift floors negative values too).
    const int x_begin = (std::max(min_sx, 0) + 255) >> 8,
              x_end = std::min(width, (max_sx >> 8) + 1);
    const int y_begin = (std::max(min_sy, 0) + 255) >> 8,
              y_end = std::min(height, (max_sy >> 8) + 1);
    // As SetUpTriangle's (snapped coordinates differ by less than 2^29).
    const int64_t area2 =
        int64_t{vx[1] - vx[0]} * (vy[2] - vy[0]) - int64_t{vy[1] - vy[0]} * (vx[2] - vx[0]);
    const bool keep = drawable & (x_begin < x_end) & (y_begin < y_end) & (area2 != 0);
    const int columns = x_end - x_begin;
    const bool large = (max_sx - min_sx >= kSmallExtent) | (max_sy - min_sy >= kSmallExtent) |
                       (columns > kMaxBlock);
    const int kind = large ? 3 : (columns > 4) + (columns > 8);
    list[kind][count[kind]] = i;
    count[kind] += keep;
  }

  // Pass 2: small triangles in blocks, then large ones with the scan-line walker of
  // RenderCoverage (64-bit, exact).
  const BoxTarget target{snapped, data, stride_, box_.x, box_.y, width, height};
  const SmallDrawers drawers = Drawers();
  for (int k = 0; k < 3; ++k) drawers.width[k](target, faces.data(), list[k], count[k]);
  Triangle t;
  for (int i = 0; i < count[3]; ++i) {
    const Eigen::Vector3i& f = faces[list[3][i]];
    if (!SetUpTriangle(projected[f[0]], projected[f[1]], projected[f[2]], width, height, &t))
      continue;
    ScanTriangle(t, [&](int y, int x0, int x1) { FillSpan(target.At(x0, y), 0, x1 - x0); });
  }
}

namespace {

// Turns the steps in row[first, box_width) into coverage: 255 where their running sum (mod 256)
// is not 0. Steps lie in [first, last] (and at box_width, ignored); 16 bytes at a time, which
// may run past `last` (and past the box into its frame and padding, restored by the caller).
void PrefixCoverage(uchar* row, int first, int last, int box_width) {
#if defined(__SSE2__)
  const __m128i zero = _mm_setzero_si128();
  __m128i carry = zero;
  int c = first;
  for (; c <= last; c += 16) {
    __m128i* p = reinterpret_cast<__m128i*>(row + c);
    __m128i v = _mm_loadu_si128(p);
    v = _mm_add_epi8(v, _mm_slli_si128(v, 1));
    v = _mm_add_epi8(v, _mm_slli_si128(v, 2));
    v = _mm_add_epi8(v, _mm_slli_si128(v, 4));
    v = _mm_add_epi8(v, _mm_slli_si128(v, 8));
    v = _mm_add_epi8(v, carry);
    const __m128i high = _mm_unpackhi_epi8(v, v);  // broadcast byte 15
    carry = _mm_shuffle_epi32(_mm_unpackhi_epi16(high, high), 0xFF);
    _mm_storeu_si128(p, _mm_andnot_si128(_mm_cmpeq_epi8(v, zero), _mm_set1_epi8(-1)));
  }
  const uchar sum = static_cast<uchar>(_mm_cvtsi128_si32(carry));
#else
  uchar sum = 0;
  int c = first;
  for (; c <= last; ++c) {
    sum = static_cast<uchar>(sum + row[c]);
    row[c] = sum != 0 ? 255 : 0;
  }
#endif
  // Past the last step the count stays at its final value.
  if (sum != 0 && c < box_width) std::memset(row + c, 255, static_cast<size_t>(box_width - c));
}

}  // namespace

ClosedSurface::ClosedSurface(const std::vector<Eigen::Vector3i>& faces) : num_faces_(faces.size()) {
  struct Directed {
    int lo, hi;
    bool reversed;  // hi -> lo
    int face;
    bool operator<(const Directed& o) const {
      if (lo != o.lo) return lo < o.lo;
      if (hi != o.hi) return hi < o.hi;
      if (reversed != o.reversed) return reversed < o.reversed;
      return face < o.face;
    }
  };
  std::vector<Directed> directed;
  directed.reserve(3 * faces.size());
  for (size_t f = 0; f < faces.size(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int a = faces[f][k], b = faces[f][(k + 1) % 3];
      if (a == b) continue;  // never crosses a row
      directed.push_back({std::min(a, b), std::max(a, b), a > b, static_cast<int>(f)});
    }
  }
  std::sort(directed.begin(), directed.end());
  for (size_t i = 0; i < directed.size();) {
    size_t j = i;
    while (j < directed.size() && directed[j].lo == directed[i].lo &&
           directed[j].hi == directed[i].hi)
      ++j;
    size_t forward = i;  // lo -> hi first, then hi -> lo
    while (forward < j && !directed[forward].reversed) ++forward;
    const size_t num_forward = forward - i, num_reversed = j - forward;
    if (num_forward != num_reversed) {
      edges_.clear();
      closed_ = false;
      return;
    }
    for (size_t m = 0; m < num_forward; ++m) {
      edges_.push_back(
          {directed[i].lo, directed[i].hi, directed[i + m].face, directed[forward + m].face});
    }
    i = j;
  }
  closed_ = true;
}

// Why the contours give RenderCoverage's pixels. RenderCoverage covers pixel p by triangle T when
// E_k(p) >= bias_k for its three edges (T oriented so that E_k > 0 inside). That is the same as
// the point q = p + (e, e^2), e > 0 infinitesimal, lying strictly inside T: where E_k(p) = 0, E_k
// at q has the sign of -dy (dy != 0) or of dx (dy = 0), positive exactly on top and left edges;
// q lies on no edge. Along the row of q (y + e^2 meets no snapped vertex: rows crossed by edge
// a -> b are those with min(a_y, b_y) <= 256 y < max(a_y, b_y)), T covers q when its left edge
// (dy < 0) has q to its right and its right edge (dy > 0) does not, so
//   [q in T] = [x >= L_left] - [x >= R_right + 1],
// with L the first column satisfying the left edge's test and R the last satisfying the right
// edge's (exact: the scan-line walker's floor divisions). The reversed edge b -> a has E = -E and
// the complementary bias, so its own "first column" is R + 1: every directed edge contributes
// c(a -> b) = +[x >= L] when it runs upwards (dy < 0), -[x >= L of its reverse] when it runs
// downwards, and c(b -> a) = -c(a -> b). The number of positive-area ("front") triangles
// covering p is the sum of c over their directed edges; pairing each with its reverse (closed
// surfaces: ClosedSurface), a pair contributes (front(face_ab) - front(face_ba)) c(a -> b), zero
// unless the orientation flips across the edge. Since every triangle is drawn (all vertices
// drawable) and the outlines' winding numbers around q sum to zero over a closed surface, a pixel
// covered by any triangle is covered by a front one, so coverage = [count >= 1]. Zero-area faces
// have no interior and count as back faces.
void CoverageBox::DrawContours(const std::vector<Eigen::Vector3i>& faces,
                               const std::vector<Eigen::Vector2d>& projected,
                               const ClosedSurface& surface) {
  const int32_t* s = snapped_.data();
  const size_t num_faces = faces.size();
  front_.resize(num_faces);
  for (size_t f = 0; f < num_faces; ++f) {
    const Eigen::Vector3i& face = faces[f];
    const int64_t x0 = s[2 * face[0]], y0 = s[2 * face[0] + 1];
    const int64_t x1 = s[2 * face[1]], y1 = s[2 * face[1] + 1];
    const int64_t x2 = s[2 * face[2]], y2 = s[2 * face[2] + 1];
    front_[f] = (x1 - x0) * (y2 - y0) - (y1 - y0) * (x2 - x0) > 0;  // as SetUpTriangle's area2
  }
  const std::vector<ClosedSurface::EdgePair>& edges = surface.edges();
  contour_.resize(edges.size());
  int num_contour = 0;
  for (size_t i = 0; i < edges.size(); ++i) {
    contour_[num_contour] = static_cast<int>(i);
    num_contour += front_[edges[i].face_ab] != front_[edges[i].face_ba];
  }

  // Each crossing adds its sign at its column to the byte there (mod 256): the box's rows become
  // the steps of the count of front triangles, which a prefix sum along the row turns into the
  // count itself. Columns are clipped to [0, box width]; the last one is the right frame column,
  // restored afterwards. Per row: the first and last column inside the box and how many
  // crossings (the count is at most that, so below 256 while a row has fewer than 255).
  const int box_x = box_.x, box_y = box_.y, box_width = box_.width, box_height = box_.height;
  const size_t stride = stride_;
  uchar* data = buffer_.data();
  uchar* first_row = data + stride + 1;              // box pixel (0, 0)
  row_first_.reserve(static_cast<size_t>(height_));  // the largest box
  row_last_.reserve(static_cast<size_t>(height_));
  row_crossings_.reserve(static_cast<size_t>(height_));
  row_first_.assign(box_height, box_width);
  row_last_.assign(box_height, -1);
  row_crossings_.assign(box_height, 0);
  const int64_t s256 = static_cast<int64_t>(kSubpixel);
  for (int j = 0; j < num_contour; ++j) {
    const ClosedSurface::EdgePair& e = edges[contour_[j]];
    int64_t fx = s[2 * e.a], fy = s[2 * e.a + 1], tx = s[2 * e.b], ty = s[2 * e.b + 1];
    if (fy == ty) continue;  // horizontal: crosses no row
    // net = front(face_ab) - front(face_ba) for a -> b; walked upwards (dy < 0, a left edge of
    // the test), which for a downward edge is its reverse with the opposite sign.
    bool positive = front_[e.face_ab] != 0;
    if (ty > fy) {
      std::swap(fx, tx);
      std::swap(fy, ty);
      positive = !positive;
    }
    const uchar step = positive ? 1 : 255;
    // Rows y with ty <= 256 y < fy, within the box.
    const int64_t y_first = std::max<int64_t>(box_y, CeilDiv(ty, s256));
    const int64_t y_last = std::min<int64_t>(box_y + box_height - 1, CeilDiv(fy, s256) - 1);
    if (y_first > y_last) continue;
    // SetUpTriangle's edge function from (fx, fy) to (tx, ty): a top-left edge (bias 0), covered
    // for x >= -floor((step_y y + offset) / step_x).
    const int64_t dx = tx - fx, dy = ty - fy;
    const int64_t step_x = -dy * s256, step_y = dx * s256, offset = dy * fx - dx * fy;
    EdgeWalk walk = StartWalk(step_y * y_first + offset, step_y, step_x);
    for (int row = static_cast<int>(y_first - box_y), end = static_cast<int>(y_last - box_y);
         row <= end; ++row) {
      const int column = static_cast<int>(std::clamp<int64_t>(-walk.f - box_x, 0, box_width));
      first_row[static_cast<size_t>(row) * stride + column] += step;
      row_first_[row] = std::min(row_first_[row], column);
      row_last_[row] = std::max(row_last_[row], std::min(column, box_width - 1));
      ++row_crossings_[row];
      walk.Step();
    }
  }
  for (int r = 0; r < box_height; ++r) {
    if (row_crossings_[r] >= 255) {  // the count might wrap: draw the triangles instead
      std::memset(data, 0, buffer_.size());
      FrameBuffer();
      used_contours_ = false;
      DrawTriangles(faces, projected);
      return;
    }
  }
  for (int r = 0; r < box_height; ++r) {
    if (row_first_[r] > row_last_[r]) continue;  // no crossing inside the box: stays 0
    PrefixCoverage(first_row + static_cast<size_t>(r) * stride, row_first_[r], row_last_[r],
                   box_width);
  }
  for (int r = 0; r < box_height; ++r) first_row[static_cast<size_t>(r) * stride + box_width] = 255;
}

void CoverageBox::AllowAvx2(bool allowed) { g_avx2_allowed = allowed; }

cv::Mat CoverageBox::coverage() const {
  if (box_.empty()) return cv::Mat();
  return cv::Mat(box_.height, box_.width, CV_8U, const_cast<uchar*>(buffer_.data()) + stride_ + 1,
                 stride_);
}

void CoverageBox::CopyTo(cv::Mat* full) const {
  full->create(height_, width_, CV_8U);
  full->setTo(0);
  if (!box_.empty()) coverage().copyTo((*full)(box_));
}

void Rasterizer::Render(const Camera& camera, const Mesh& mesh,
                        const std::vector<Eigen::Vector3d>& vertices_in_world,
                        const RasterOutputs& what, const Shading* shading, RasterBuffers* out) {
  const int width = camera.width, height = camera.height;
  const size_t n = vertices_in_world.size();
  vertices_in_camera_.resize(n);
  projected_.resize(n);
  depth_.resize(n);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d p = camera.cam_from_world * vertices_in_world[i];
    vertices_in_camera_[i] = p;
    depth_[i] = p[2];
    projected_[i] = p[2] > near_mm ? camera.ProjectFromCamera(p) : Eigen::Vector2d(nan, nan);
  }
  if (!what.depth && !what.normals && !what.colour) {
    RenderCoverage(camera, mesh.faces, projected_, &out->coverage);
    return;
  }

  out->coverage.create(height, width, CV_8U);
  out->coverage.setTo(0);
  out->depth.create(height, width, CV_32F);
  out->depth.setTo(kInfinity);
  out->triangle_id.create(height, width, CV_32S);
  out->triangle_id.setTo(-1);
  out->barycentrics.create(height, width, CV_32FC3);
  out->barycentrics.setTo(cv::Scalar::all(0));

  Triangle t;
  int covered_x0 = width, covered_x1 = -1, covered_y0 = height, covered_y1 = -1;
  const int num_faces = mesh.NumFaces();
  for (int face = 0; face < num_faces; ++face) {
    const Eigen::Vector3i& f = mesh.faces[face];
    if (!SetUpTriangle(projected_[f[0]], projected_[f[1]], projected_[f[2]], width, height, &t))
      continue;
    double inv_z[3];  // per oriented vertex
    for (int k = 0; k < 3; ++k) inv_z[k] = 1.0 / depth_[f[t.order[k]]];
    const double inv_area = 1.0 / static_cast<double>(t.area2);
    // Perspective-correct weights w_k = lambda_k / z_k are affine along a row: walk them.
    double step[3];
    for (int k = 0; k < 3; ++k) step[k] = static_cast<double>(t.step_x[k]) * inv_area * inv_z[k];
    ScanTriangle(t, [&](int y, int x0, int x1) {
      FillSpan(out->coverage.ptr<uchar>(y), x0, x1);
      covered_y0 = std::min(covered_y0, y);
      covered_y1 = std::max(covered_y1, y);
      covered_x0 = std::min(covered_x0, x0);
      covered_x1 = std::max(covered_x1, x1);
      double w[3];
      for (int k = 0; k < 3; ++k) {
        w[k] = static_cast<double>(t.step_y[k] * y + t.offset[k] + t.step_x[k] * x0) * inv_area *
               inv_z[k];
      }
      float* depth = out->depth.ptr<float>(y);
      int* ids = out->triangle_id.ptr<int>(y);
      cv::Vec3f* bary = out->barycentrics.ptr<cv::Vec3f>(y);
      for (int x = x0; x <= x1; ++x) {
        const double sum = w[0] + w[1] + w[2];  // 1 / z
        if (sum * depth[x] > 1.0) {             // nearer (also against +inf)
          const double z = 1.0 / sum;
          depth[x] = static_cast<float>(z);
          ids[x] = face;
          for (int k = 0; k < 3; ++k) bary[x][t.order[k]] = static_cast<float>(w[k] * z);
        }
        for (int k = 0; k < 3; ++k) w[k] += step[k];
      }
    });
  }
  if (!what.normals && !what.colour) return;

  // Area-weighted vertex normals of the posed mesh; cross products are rotation invariant, so
  // they are computed directly in the camera frame.
  normals_in_camera_.assign(n, Eigen::Vector3d::Zero());
  for (const Eigen::Vector3i& f : mesh.faces) {
    const Eigen::Vector3d& a = vertices_in_camera_[f[0]];
    const Eigen::Vector3d normal =
        (vertices_in_camera_[f[1]] - a).cross(vertices_in_camera_[f[2]] - a);
    for (int k = 0; k < 3; ++k) normals_in_camera_[f[k]] += normal;
  }
  for (Eigen::Vector3d& normal : normals_in_camera_) {
    const double norm = normal.norm();
    if (norm > 0) normal /= norm;
  }

  const Shading defaults;
  const Shading& shade = shading != nullptr ? *shading : defaults;
  const bool textured = what.colour && !shade.texture.empty() && mesh.HasTexcoords();
  if (textured && shade.texture.type() != CV_8UC3)
    CV_Error(cv::Error::StsBadArg, "Shading::texture must be CV_8UC3");
  const bool vertex_coloured = what.colour && !textured && shade.vertex_rgb.size() == n;
  const Eigen::Vector3d light = shade.light_direction_in_camera.normalized();
  if (what.normals) {
    out->normals.create(height, width, CV_32FC3);
    out->normals.setTo(cv::Scalar::all(0));
  }
  if (what.colour) {
    out->colour.create(height, width, CV_8UC3);
    out->colour.setTo(cv::Scalar(shade.background[0], shade.background[1], shade.background[2]));
  }
  const double tex_cols = textured ? shade.texture.cols - 1.0 : 0.0;
  const double tex_rows = textured ? shade.texture.rows - 1.0 : 0.0;

  // Deferred: shade only the visible surface, within the covered box.
  for (int y = covered_y0; y <= covered_y1; ++y) {
    const int* ids = out->triangle_id.ptr<int>(y);
    const cv::Vec3f* bary = out->barycentrics.ptr<cv::Vec3f>(y);
    for (int x = covered_x0; x <= covered_x1; ++x) {
      const int face = ids[x];
      if (face < 0) continue;
      const Eigen::Vector3i& f = mesh.faces[face];
      const double b[3] = {bary[x][0], bary[x][1], bary[x][2]};
      Eigen::Vector3d normal = b[0] * normals_in_camera_[f[0]] + b[1] * normals_in_camera_[f[1]] +
                               b[2] * normals_in_camera_[f[2]];
      const double norm = normal.norm();
      if (norm > 0) normal /= norm;
      if (what.normals) {
        out->normals.at<cv::Vec3f>(y, x) =
            cv::Vec3f(static_cast<float>(normal[0]), static_cast<float>(normal[1]),
                      static_cast<float>(normal[2]));
      }
      if (!what.colour) continue;
      const Eigen::Vector3d point = b[0] * vertices_in_camera_[f[0]] +
                                    b[1] * vertices_in_camera_[f[1]] +
                                    b[2] * vertices_in_camera_[f[2]];
      if (normal.dot(point) > 0) normal = -normal;  // two-sided: face the camera
      const double intensity = shade.ambient + shade.diffuse * std::max(0.0, normal.dot(light));
      cv::Vec3f albedo(255, 255, 255);  // BGR
      if (textured) {
        const Eigen::Vector3i& ft = mesh.face_texcoords[face];
        const Eigen::Vector2d uv = b[0] * mesh.texcoords[ft[0]] + b[1] * mesh.texcoords[ft[1]] +
                                   b[2] * mesh.texcoords[ft[2]];
        albedo = SampleBilinear(shade.texture, uv[0] * tex_cols, (1.0 - uv[1]) * tex_rows);
      } else if (vertex_coloured) {
        const Eigen::Vector3f rgb = static_cast<float>(b[0]) * shade.vertex_rgb[f[0]] +
                                    static_cast<float>(b[1]) * shade.vertex_rgb[f[1]] +
                                    static_cast<float>(b[2]) * shade.vertex_rgb[f[2]];
        albedo = cv::Vec3f(rgb[2], rgb[1], rgb[0]) * 255.0f;
      }
      cv::Vec3b& pixel = out->colour.at<cv::Vec3b>(y, x);
      for (int c = 0; c < 3; ++c) pixel[c] = cv::saturate_cast<uchar>(albedo[c] * intensity);
    }
  }
}

}  // namespace deepcap
