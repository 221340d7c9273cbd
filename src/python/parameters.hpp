// Keyword arguments -> the core's Parameters structs, by field name (doc/python.md lists them).
// Unknown names raise TypeError (as Python does for a bad keyword), values of the wrong type
// TypeError, out-of-range values ValueError (from the struct's validate()).
#pragma once

#include <pybind11/pybind11.h>

#include <map>
#include <string>
#include <utility>
#include <vector>

namespace haf_grasp {
namespace python {

namespace py = pybind11;

/// Scalar fields of a Parameters struct P, by the name Python uses (the C++ field name).
template <class P>
struct ScalarFields {
  std::map<std::string, double P::*> doubles;
  std::map<std::string, int P::*> ints;
  std::map<std::string, unsigned P::*> unsigneds;
  std::map<std::string, bool P::*> bools;
  std::map<std::string, std::string P::*> strings;

  /// Sets @p key from @p value; false if @p key is not one of these fields.
  /// @throw py::type_error naming the key when the value has the wrong type.
  bool set(P& p, const std::string& key, const py::handle& value) const {
    try {
      if (auto d = doubles.find(key); d != doubles.end()) {
        p.*(d->second) = py::cast<double>(value);
      } else if (auto i = ints.find(key); i != ints.end()) {
        requireInt(key, value);
        p.*(i->second) = py::cast<int>(value);
      } else if (auto u = unsigneds.find(key); u != unsigneds.end()) {
        requireInt(key, value);
        p.*(u->second) = py::cast<unsigned>(value);
      } else if (auto b = bools.find(key); b != bools.end()) {
        if (!py::isinstance<py::bool_>(value))
          throw py::type_error(key + ": expected True or False");
        p.*(b->second) = py::cast<bool>(value);
      } else if (auto s = strings.find(key); s != strings.end()) {
        if (!py::isinstance<py::str>(value)) throw py::type_error(key + ": expected a string");
        p.*(s->second) = py::cast<std::string>(value);
      } else {
        return false;
      }
    } catch (const py::cast_error&) {
      throw py::type_error(key + ": expected a number, got " +
                           py::str(py::type::of(value)).cast<std::string>());
    }
    return true;
  }

  void get(const P& p, py::dict& out) const {
    for (const auto& [k, m] : doubles) out[k.c_str()] = p.*m;
    for (const auto& [k, m] : ints) out[k.c_str()] = p.*m;
    for (const auto& [k, m] : unsigneds) out[k.c_str()] = p.*m;
    for (const auto& [k, m] : bools) out[k.c_str()] = p.*m;
    for (const auto& [k, m] : strings) out[k.c_str()] = p.*m;
  }

  std::vector<std::string> names() const {
    std::vector<std::string> n;
    for (const auto& kv : doubles) n.push_back(kv.first);
    for (const auto& kv : ints) n.push_back(kv.first);
    for (const auto& kv : unsigneds) n.push_back(kv.first);
    for (const auto& kv : bools) n.push_back(kv.first);
    for (const auto& kv : strings) n.push_back(kv.first);
    return n;
  }

 private:
  static void requireInt(const std::string& key, const py::handle& value) {
    if (py::isinstance<py::bool_>(value) || !PyIndex_Check(value.ptr()))
      throw py::type_error(key + ": expected an integer");
  }
};

/// "unexpected parameter 'x' (known: a, b, ...)" as a TypeError.
[[noreturn]] void unknownParameter(const std::string& owner, const std::string& key,
                                   std::vector<std::string> known);

}  // namespace python
}  // namespace haf_grasp
