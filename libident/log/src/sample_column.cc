#include "gmaw/log/sample_column.h"

#include <algorithm>
#include <cmath>

namespace gmaw {

SampleColumn& SampleColumn::operator=(std::initializer_list<double> values) {
  values_.assign(values.begin(), values.end());
  return *this;
}

SampleColumn& SampleColumn::operator=(const std::vector<double>& values) {
  values_.assign(values.begin(), values.end());
  return *this;
}

TimeColumn& TimeColumn::operator=(std::initializer_list<double> values) {
  clear();
  for (double t : values) push_back(t);
  return *this;
}

TimeColumn& TimeColumn::operator=(const std::vector<double>& values) {
  clear();
  for (double t : values) push_back(t);
  return *this;
}

TimeColumn TimeColumn::Uniform(double t0_s, double step_s, std::size_t n) {
  TimeColumn column;
  const std::size_t whole = n / kBlockSamples;
  column.blocks_.reserve(whole);
  for (std::size_t b = 0; b < whole; ++b) {
    Block block;
    block.base_s = t0_s + static_cast<double>(b * kBlockSamples) * step_s;
    block.step_s = step_s;
    column.blocks_.push_back(block);
  }
  column.size_ = whole * kBlockSamples;
  for (std::size_t k = column.size_; k < n; ++k) {
    column.pending_.push_back(t0_s + static_cast<double>(k) * step_s);
  }
  column.size_ = n;
  return column;
}

void TimeColumn::clear() {
  blocks_.clear();
  offsets_.clear();
  written_.clear();
  pending_.clear();
  size_ = 0;
}

void TimeColumn::shrink_to_fit() {
  blocks_.shrink_to_fit();
  offsets_.shrink_to_fit();
  written_.shrink_to_fit();
}

void TimeColumn::Seal() {
  const std::vector<double>& t = pending_;
  const std::size_t n = t.size();
  Block block;
  block.base_s = t.front();
  block.step_s = (t.back() - t.front()) / static_cast<double>(n - 1);
  const double tolerance = kTimeResolution * std::abs(block.step_s);
  const auto line = [&](std::size_t j) {
    return block.base_s + static_cast<double>(j) * block.step_s;
  };
  bool uniform = true;
  for (std::size_t j = 0; j < n && uniform; ++j) {
    uniform = std::abs(line(j) - t[j]) <= tolerance;
  }
  if (uniform) {
    block.kind = Kind::kUniform;
  } else {
    const std::size_t at = offsets_.size();
    bool close = true;
    for (std::size_t j = 0; j < n; ++j) {
      const auto offset = static_cast<float>(t[j] - line(j));
      close = close && std::abs(line(j) + static_cast<double>(offset) - t[j]) <= tolerance;
      offsets_.push_back(offset);
    }
    if (close) {
      block.kind = Kind::kOffsets;
      block.at = at;
    } else {
      offsets_.resize(at);
      block.kind = Kind::kAsWritten;
      block.at = written_.size();
      written_.insert(written_.end(), t.begin(), t.end());
    }
  }
  blocks_.push_back(block);
  pending_.clear();
}

bool TimeColumn::operator==(const TimeColumn& other) const {
  if (size_ != other.size_) return false;
  for (std::size_t k = 0; k < size_; ++k) {
    if ((*this)[k] != other[k]) return false;
  }
  return true;
}

std::size_t TimeColumn::bytes() const {
  return blocks_.capacity() * sizeof(Block) + offsets_.capacity() * sizeof(float) +
         written_.capacity() * sizeof(double) + pending_.capacity() * sizeof(double);
}

TimeColumn::Census TimeColumn::census() const {
  Census census;
  for (const Block& block : blocks_) {
    switch (block.kind) {
      case Kind::kUniform: ++census.uniform; break;
      case Kind::kOffsets: ++census.offsets; break;
      case Kind::kAsWritten: ++census.as_written; break;
    }
  }
  return census;
}

}  // namespace gmaw
