// Shared helpers of the cosim Python module (python/): numpy arrays that view C++
// memory owned by a Python object (no copy), or own a moved C++ buffer.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

namespace cosim::py {

namespace pyb = pybind11;

// A read-only array over `data` kept alive by `owner` (the Python object holding it).
template <class T>
pyb::array_t<T> View(pyb::handle owner, const T* data, std::vector<pyb::ssize_t> shape,
                     std::vector<pyb::ssize_t> strides = {}) {
  if (strides.empty()) {
    strides.assign(shape.size(), sizeof(T));
    for (size_t i = shape.size(); i-- > 1;) strides[i - 1] = strides[i] * shape[i];
  }
  pyb::array_t<T> a(shape, strides, data, owner);
  pyb::detail::array_proxy(a.ptr())->flags &= ~pyb::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

// An array that owns a moved std::vector (no copy of the elements).
template <class T>
pyb::array_t<T> Own(std::vector<T>&& v, std::vector<pyb::ssize_t> shape) {
  auto* heap = new std::vector<T>(std::move(v));
  pyb::capsule free_when_done(heap, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return pyb::array_t<T>(shape, heap->data(), free_when_done);
}
template <class T>
pyb::array_t<T> Own(std::vector<T>&& v) {
  const pyb::ssize_t n = static_cast<pyb::ssize_t>(v.size());
  return Own(std::move(v), {n});
}

// An Eigen matrix moved into an array (column-major data, no copy of the elements).
inline pyb::array_t<double> Own(Eigen::MatrixXd&& m) {
  auto* heap = new Eigen::MatrixXd(std::move(m));
  pyb::capsule free_when_done(heap, [](void* p) { delete static_cast<Eigen::MatrixXd*>(p); });
  return pyb::array_t<double>({heap->rows(), heap->cols()},
                              {static_cast<pyb::ssize_t>(sizeof(double)),
                               static_cast<pyb::ssize_t>(sizeof(double) * heap->rows())},
                              heap->data(), free_when_done);
}

// (n, 3) array copied from a list of 3-vectors.
inline pyb::array_t<double> Points(const std::vector<Eigen::Vector3d>& p) {
  std::vector<double> v(3 * p.size());
  for (size_t i = 0; i < p.size(); ++i)
    for (int k = 0; k < 3; ++k) v[3 * i + k] = p[i][k];
  return Own(std::move(v), {static_cast<pyb::ssize_t>(p.size()), 3});
}

inline Eigen::Matrix4d ToMatrix(const Eigen::Isometry3d& x) { return x.matrix(); }
Eigen::Isometry3d ToIsometry(const Eigen::Matrix4d& m, const std::string& what);

void BindMocap(pyb::module_& m);
void BindMultibody(pyb::module_& m);
void BindEmg(pyb::module_& m);
void BindFem(pyb::module_& m);
void BindExperiments(pyb::module_& m);
void BindCoupling(pyb::module_& m);
void BindSweep(pyb::module_& m);

}  // namespace cosim::py
