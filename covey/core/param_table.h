// ParamTable<T>: a typed parameter struct declared once. Each row names a field of T, its type,
// default, range and doc (with the default's source); from the one table come the ParamDefs that
// validation, `covey algos` and the docs use, and resolve(), which reads a validated ParamValues
// into a T once, so hot loops read fields, not strings.
//
//   struct PpoParams { double lr; int64_t epochs; bool clip_value; std::string reward_norm; };
//   const ParamTable<PpoParams>& ppo_table() {
//     static const auto t = ParamTable<PpoParams>()
//         .real("lr", &PpoParams::lr, 5e-4, 1e-7, 1.0, "actor learning rate (config.py: lr 5e-4)")
//         .integer("epochs", &PpoParams::epochs, 15, 1, 1000, "passes over each batch (ppo_epoch 15)");
//     return t;
//   }
//   PpoParams p = ppo_table().resolve(values);  // values from resolve_params(.., ppo_table().defs(), ..)
//
// A name appears once per table (a second row with the same name throws std::logic_error: a
// programming error, found by the first test that builds the table).
#pragma once

#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "covey/core/params.h"

namespace covey {

template <class T>
class ParamTable {
 public:
  ParamTable& real(std::string name, double T::*field, double def, double min, double max, std::string doc) {
    return add(ParamDef::real(std::move(name), def, min, max, std::move(doc)),
               [field](T& t, const ParamValues& v, const std::string& n) { t.*field = v.get_double(n); });
  }
  ParamTable& integer(std::string name, int64_t T::*field, int64_t def, int64_t min, int64_t max, std::string doc) {
    return add(ParamDef::integer(std::move(name), def, min, max, std::move(doc)),
               [field](T& t, const ParamValues& v, const std::string& n) { t.*field = v.get_int(n); });
  }
  ParamTable& boolean(std::string name, bool T::*field, bool def, std::string doc) {
    return add(ParamDef::boolean(std::move(name), def, std::move(doc)),
               [field](T& t, const ParamValues& v, const std::string& n) { t.*field = v.get_bool(n); });
  }
  ParamTable& choice(std::string name, std::string T::*field, std::string def, std::vector<std::string> choices,
                     std::string doc) {
    return add(ParamDef::choice(std::move(name), std::move(def), std::move(choices), std::move(doc)),
               [field](T& t, const ParamValues& v, const std::string& n) { t.*field = v.get_choice(n); });
  }
  ParamTable& text(std::string name, std::string T::*field, std::string def, std::string doc) {
    return add(ParamDef::text(std::move(name), std::move(def), std::move(doc)),
               [field](T& t, const ParamValues& v, const std::string& n) { t.*field = v.get_text(n); });
  }

  const std::vector<ParamDef>& defs() const { return defs_; }

  // Every field from `values` (resolved against defs(), or a superset of them).
  T resolve(const ParamValues& values) const {
    T t{};
    for (size_t i = 0; i < defs_.size(); ++i) readers_[i](t, values, defs_[i].name);
    return t;
  }
  // Every field at its default.
  T defaults() const { return resolve(resolve_params("defaults", defs_, {})); }

 private:
  using Reader = std::function<void(T&, const ParamValues&, const std::string&)>;
  ParamTable& add(ParamDef def, Reader reader) {
    for (const auto& d : defs_) {
      if (d.name == def.name) throw std::logic_error("ParamTable: parameter '" + def.name + "' declared twice");
    }
    defs_.push_back(std::move(def));
    readers_.push_back(std::move(reader));
    return *this;
  }
  std::vector<ParamDef> defs_;
  std::vector<Reader> readers_;
};

}  // namespace covey
