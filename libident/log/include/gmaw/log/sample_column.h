#pragma once

// The storage of a weld log's columns, sized for logs of gigabytes: a
// sampled signal in float32, the time column as the uniform clock it
// almost always is. A 100 kHz log of time, E_W, i_W and u_arc written as
// "%g" text takes about 26 bytes a row; read, it takes 12 (INTERFACES.md,
// "Memory").
//
//   SampleColumn  x_k stored as float32: 24 bits of mantissa, a relative
//                 resolution of 6e-8, far finer than the 12 to 16 bits of
//                 any acquisition's ADC (0.15 A in 500 A is 3e-4).
//   TimeColumn    t_k in blocks of kBlockSamples: a block on a uniform
//                 clock is kept as t_k = t_b + (k - k_b) T_b (no bytes per
//                 sample); a jittered block keeps each sample's offset
//                 from that line in float32; a block with a gap in it
//                 keeps its times as written. Every t_k reads back within
//                 kTimeResolution T_b of the value it was given.

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <iterator>
#include <memory>
#include <new>
#include <utility>
#include <span>
#include <vector>

namespace gmaw {

// An allocator that leaves new elements uninitialised: a reader sizes a
// column for the rows it foresees and writes each as it parses it, so the
// room it does not use is never touched and never becomes resident.
template <typename T>
struct UninitialisedAllocator : std::allocator<T> {
  template <typename U>
  struct rebind {
    using other = UninitialisedAllocator<U>;
  };
  UninitialisedAllocator() = default;
  template <typename U>
  UninitialisedAllocator(const UninitialisedAllocator<U>&) noexcept {}  // NOLINT: rebinding
  template <typename U>
  void construct(U* at) noexcept {
    ::new (static_cast<void*>(at)) U;
  }
  template <typename U, typename... Args>
  void construct(U* at, Args&&... args) {
    ::new (static_cast<void*>(at)) U(std::forward<Args>(args)...);
  }
};

class SampleColumn {
 public:
  using value_type = float;
  using const_iterator = const float*;
  SampleColumn() = default;
  SampleColumn(std::initializer_list<double> values) { *this = values; }
  SampleColumn(const std::vector<double>& values) { *this = values; }  // NOLINT: a column is its values
  SampleColumn& operator=(std::initializer_list<double> values);
  SampleColumn& operator=(const std::vector<double>& values);

  std::size_t size() const { return values_.size(); }
  bool empty() const { return values_.empty(); }
  double operator[](std::size_t k) const { return values_[k]; }
  double front() const { return values_.front(); }
  double back() const { return values_.back(); }
  // Writes go through Set: x[k] = v would not say that v is rounded.
  void Set(std::size_t k, double value) { values_[k] = static_cast<float>(value); }
  void push_back(double value) { values_.push_back(static_cast<float>(value)); }
  void pop_back() { values_.pop_back(); }
  // x_k = f(x_k) for every sample.
  template <typename F>
  void Apply(F f) {
    for (float& x : values_) x = static_cast<float>(f(static_cast<double>(x)));
  }
  void assign(std::size_t n, double value) { values_.assign(n, static_cast<float>(value)); }
  void resize(std::size_t n, double value = 0) { values_.resize(n, static_cast<float>(value)); }
  void reserve(std::size_t n) { values_.reserve(n); }
  void clear() { values_.clear(); }
  void shrink_to_fit() { values_.shrink_to_fit(); }
  std::size_t capacity() const { return values_.capacity(); }

  const float* begin() const { return values_.data(); }
  const float* end() const { return values_.data() + values_.size(); }
  float* data() { return values_.data(); }
  const float* data() const { return values_.data(); }

  std::span<const float> span() const { return values_; }
  std::vector<double> ToVector() const { return {values_.begin(), values_.end()}; }
  bool operator==(const SampleColumn& other) const { return values_ == other.values_; }

  // Room for n samples whose values are left unset, to be written through
  // data() before they are read.
  void resize_for_writing(std::size_t n) { values_.resize(n); }

 private:
  std::vector<float, UninitialisedAllocator<float>> values_;
};

class TimeColumn {
 public:
  using value_type = double;
  static constexpr std::size_t kBlockBits = 10;
  static constexpr std::size_t kBlockSamples = std::size_t{1} << kBlockBits;
  // What a stored time may differ from the one given, in steps of its
  // block: far below anything a tool resolves (a phase boundary is placed
  // to a sample), and above the rounding of t_b + j T_b in double even
  // at hours into a log.
  static constexpr double kTimeResolution = 1e-6;

  TimeColumn() = default;
  TimeColumn(std::initializer_list<double> values) { *this = values; }
  TimeColumn(const std::vector<double>& values) { *this = values; }  // NOLINT: a column is its values
  TimeColumn& operator=(std::initializer_list<double> values);
  TimeColumn& operator=(const std::vector<double>& values);
  // t_k = t0_s + k step_s for k < n.
  static TimeColumn Uniform(double t0_s, double step_s, std::size_t n);

  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  double operator[](std::size_t k) const {
    const std::size_t b = k >> kBlockBits;
    const std::size_t j = k & (kBlockSamples - 1);
    if (b == blocks_.size()) return pending_[j];
    const Block& block = blocks_[b];
    const double line = block.base_s + static_cast<double>(j) * block.step_s;
    switch (block.kind) {
      case Kind::kUniform: return line;
      case Kind::kOffsets: return line + static_cast<double>(offsets_[block.at + j]);
      case Kind::kAsWritten: break;
    }
    return written_[block.at + j];
  }
  double front() const { return (*this)[0]; }
  double back() const { return (*this)[size_ - 1]; }
  // f(k, t_k) for every sample in order, decoded a block at a time (the
  // loops over a whole log: a few times faster than operator[]).
  template <typename F>
  void ForEach(F f) const {
    std::size_t k = 0;
    for (const Block& block : blocks_) {
      for (std::size_t j = 0; j < kBlockSamples; ++j, ++k) {
        const double line = block.base_s + static_cast<double>(j) * block.step_s;
        switch (block.kind) {
          case Kind::kUniform: f(k, line); break;
          case Kind::kOffsets: f(k, line + static_cast<double>(offsets_[block.at + j])); break;
          case Kind::kAsWritten: f(k, written_[block.at + j]); break;
        }
      }
    }
    for (const double t : pending_) f(k++, t);
  }
  // f(k, t_k+1 - t_k) for k = 0 .. size() - 2, in order.
  template <typename F>
  void ForEachStep(F f) const {
    double previous = 0;
    ForEach([&](std::size_t k, double t) {
      if (k > 0) f(k - 1, t - previous);
      previous = t;
    });
  }
  void push_back(double t_s) {
    pending_.push_back(t_s);
    ++size_;
    if (pending_.size() == kBlockSamples) Seal();
  }
  // t_k = f(t_k), and t_k = t_s: the column built again (O(n)), for
  // repairs and tests, not for a reader's loop.
  template <typename F>
  void Apply(F f) {
    std::vector<double> t = ToVector();
    for (double& x : t) x = f(x);
    *this = t;
  }
  void Set(std::size_t k, double t_s) {
    std::vector<double> t = ToVector();
    t[k] = t_s;
    *this = t;
  }
  void clear();
  void reserve(std::size_t) {}  // blocks are sealed as they fill
  void shrink_to_fit();

  // The bytes held, for the memory figures.
  std::size_t bytes() const;
  // How many blocks are stored each way (tests and the memory figures).
  struct Census {
    std::size_t uniform = 0, offsets = 0, as_written = 0;
  };
  Census census() const;

  class Iterator;
  using const_iterator = Iterator;
  class Iterator {
   public:
    using iterator_category = std::random_access_iterator_tag;
    using value_type = double;
    using difference_type = std::ptrdiff_t;
    using pointer = void;
    using reference = double;
    Iterator(const TimeColumn* column, std::size_t k) : column_(column), k_(k) {}
    double operator*() const { return (*column_)[k_]; }
    double operator[](difference_type d) const { return (*column_)[k_ + static_cast<std::size_t>(d)]; }
    Iterator& operator++() { ++k_; return *this; }
    Iterator operator++(int) { Iterator was = *this; ++k_; return was; }
    Iterator& operator--() { --k_; return *this; }
    Iterator& operator+=(difference_type d) { k_ += static_cast<std::size_t>(d); return *this; }
    Iterator& operator-=(difference_type d) { k_ -= static_cast<std::size_t>(d); return *this; }
    Iterator operator+(difference_type d) const { return {column_, k_ + static_cast<std::size_t>(d)}; }
    Iterator operator-(difference_type d) const { return {column_, k_ - static_cast<std::size_t>(d)}; }
    difference_type operator-(const Iterator& other) const {
      return static_cast<difference_type>(k_) - static_cast<difference_type>(other.k_);
    }
    bool operator==(const Iterator& other) const { return k_ == other.k_; }
    bool operator!=(const Iterator& other) const { return k_ != other.k_; }
    bool operator<(const Iterator& other) const { return k_ < other.k_; }

   private:
    const TimeColumn* column_;
    std::size_t k_;
  };
  Iterator begin() const { return {this, 0}; }
  Iterator end() const { return {this, size_}; }

  std::vector<double> ToVector() const { return {begin(), end()}; }
  bool operator==(const TimeColumn& other) const;

 private:
  enum class Kind : std::uint8_t { kUniform, kOffsets, kAsWritten };
  struct Block {
    double base_s = 0;
    double step_s = 0;
    std::size_t at = 0;  // into offsets_ or written_
    Kind kind = Kind::kUniform;
  };
  // Stores the full pending block the cheapest way that reads it back
  // within kTimeResolution of its steps.
  void Seal();

  std::vector<Block> blocks_;
  std::vector<float> offsets_;
  std::vector<double> written_;
  std::vector<double> pending_;  // the last block, not yet full
  std::size_t size_ = 0;
};

}  // namespace gmaw
