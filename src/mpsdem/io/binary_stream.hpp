#pragma once
// Little binary (de)serialiser for checkpoints: plain values and vectors of trivially copyable
// values, appended to a byte string; the reader checks every length against what is left, so a
// truncated or foreign file is an error, never a crash or a huge allocation.
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

#include <Eigen/Core>

#include "mpsdem/core/error.hpp"

namespace mpsdem {

// Values stored as their bytes: trivially copyable types and fixed-size Eigen matrices (plain
// arrays of scalars, though Eigen does not declare them trivially copyable).
template <class T>
struct IsFixedEigen : std::false_type {};
template <class S, int R, int C, int O, int MR, int MC>
struct IsFixedEigen<Eigen::Matrix<S, R, C, O, MR, MC>> : std::bool_constant<(R > 0 && C > 0)> {};
template <class T>
inline constexpr bool kStoredAsBytes = std::is_trivially_copyable_v<T> || IsFixedEigen<T>::value;

class BinaryWriter {
 public:
  template <class T>
  void put(const T& v) {
    static_assert(kStoredAsBytes<T>);
    bytes_.append(reinterpret_cast<const char*>(static_cast<const void*>(&v)), sizeof(T));
  }
  template <class T>
  void put_vector(const std::vector<T>& v) {
    static_assert(kStoredAsBytes<T>);
    put<std::uint64_t>(v.size());
    bytes_.append(reinterpret_cast<const char*>(static_cast<const void*>(v.data())), v.size() * sizeof(T));
  }
  void put_string(const std::string& s) {
    put<std::uint64_t>(s.size());
    bytes_.append(s);
  }
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
};

class BinaryReader {
 public:
  // what: the file's name, for messages.
  BinaryReader(std::string bytes, std::string what) : bytes_(std::move(bytes)), what_(std::move(what)) {}

  template <class T>
  T get() {
    static_assert(kStoredAsBytes<T>);
    need(sizeof(T));
    T v;
    std::memcpy(static_cast<void*>(&v), bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  template <class T>
  void get_vector(std::vector<T>& v) {
    static_assert(kStoredAsBytes<T>);
    const auto n = get<std::uint64_t>();
    if (n > (bytes_.size() - pos_) / sizeof(T)) fail("a vector longer than the file");
    v.resize(n);
    std::memcpy(static_cast<void*>(v.data()), bytes_.data() + pos_, n * sizeof(T));
    pos_ += n * sizeof(T);
  }
  std::string get_string() {
    const auto n = get<std::uint64_t>();
    need(n);
    std::string s = bytes_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  bool at_end() const { return pos_ == bytes_.size(); }
  [[noreturn]] void fail(const std::string& problem) const {
    throw InputError(what_, "not a usable checkpoint: " + problem);
  }

 private:
  void need(std::uint64_t n) const {
    if (n > bytes_.size() - pos_) fail("truncated");
  }
  std::string bytes_;
  std::string what_;
  std::size_t pos_ = 0;
};

}  // namespace mpsdem
