#include "simtune/parameters.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "errors/number_text.hpp"

namespace simtune {

const char* to_string(ParamType type) {
  switch (type) {
    case ParamType::kReal:
      return "real";
    case ParamType::kInteger:
      return "integer";
    case ParamType::kBool:
      return "bool";
    case ParamType::kString:
      return "string";
    case ParamType::kEnum:
      return "enum";
    case ParamType::kPath:
      return "path";
    case ParamType::kRealList:
      return "real list";
    case ParamType::kStringList:
      return "string list";
  }
  return "?";
}

namespace {
std::string format_number(double v) {
  std::ostringstream out;
  out.precision(12);
  out << v;
  return out.str();
}
}  // namespace

std::string to_string(const Value& value) {
  struct Visitor {
    std::string operator()(std::monostate) const { return "(none)"; }
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(std::int64_t i) const { return std::to_string(i); }
    std::string operator()(double d) const { return format_number(d); }
    std::string operator()(const std::string& s) const { return "'" + s + "'"; }
    std::string operator()(const std::vector<double>& v) const {
      std::string out = "[";
      for (std::size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + format_number(v[i]);
      return out + "]";
    }
    std::string operator()(const std::vector<std::string>& v) const {
      std::string out = "[";
      for (std::size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + v[i];
      return out + "]";
    }
  };
  return std::visit(Visitor{}, value);
}

ParamSpec& Schema::add(ParamSpec spec) {
  // Two declarations of one name are a bug in the plugin (a copied line, a shared block declared
  // twice): refuse it instead of letting the second silently replace the first.
  for (const auto& p : params_)
    if (p.name == spec.name) throw std::logic_error("duplicate parameter '" + spec.name + "'");
  params_.push_back(std::move(spec));
  return params_.back();
}

ParamSpec& Schema::real(std::string name, std::optional<double> def, std::string doc) {
  ParamSpec s;
  s.name = std::move(name);
  s.type = ParamType::kReal;
  s.doc = std::move(doc);
  if (def) s.default_value = *def;
  return add(std::move(s));
}
ParamSpec& Schema::integer(std::string name, std::optional<std::int64_t> def, std::string doc) {
  ParamSpec s;
  s.name = std::move(name);
  s.type = ParamType::kInteger;
  s.doc = std::move(doc);
  if (def) s.default_value = *def;
  return add(std::move(s));
}
ParamSpec& Schema::boolean(std::string name, bool def, std::string doc) {
  ParamSpec s;
  s.name = std::move(name);
  s.type = ParamType::kBool;
  s.doc = std::move(doc);
  s.default_value = def;
  return add(std::move(s));
}
ParamSpec& Schema::string(std::string name, std::optional<std::string> def, std::string doc) {
  ParamSpec s;
  s.name = std::move(name);
  s.type = ParamType::kString;
  s.doc = std::move(doc);
  if (def) s.default_value = *def;
  return add(std::move(s));
}
ParamSpec& Schema::choice(std::string name, std::string def, std::vector<std::string> allowed,
                          std::string doc) {
  ParamSpec s;
  s.name = std::move(name);
  s.type = ParamType::kEnum;
  s.doc = std::move(doc);
  s.default_value = std::move(def);
  s.allowed = std::move(allowed);
  return add(std::move(s));
}
ParamSpec& Schema::path(std::string name, std::optional<std::string> def, std::string doc) {
  ParamSpec s;
  s.name = std::move(name);
  s.type = ParamType::kPath;
  s.doc = std::move(doc);
  if (def) s.default_value = *def;
  return add(std::move(s));
}
ParamSpec& Schema::real_list(std::string name, std::optional<std::vector<double>> def,
                             std::string doc) {
  ParamSpec s;
  s.name = std::move(name);
  s.type = ParamType::kRealList;
  s.doc = std::move(doc);
  if (def) s.default_value = *def;
  return add(std::move(s));
}
ParamSpec& Schema::string_list(std::string name, std::optional<std::vector<std::string>> def,
                               std::string doc) {
  ParamSpec s;
  s.name = std::move(name);
  s.type = ParamType::kStringList;
  s.doc = std::move(doc);
  if (def) s.default_value = *def;
  return add(std::move(s));
}

const ParamSpec* Schema::find(const std::string& name) const {
  for (const auto& p : params_)
    if (p.name == name) return &p;
  return nullptr;
}

void Parameters::set(const std::string& name, Value value, SourceMark mark, bool defaulted) {
  entries_[name] = Entry{std::move(value), std::move(mark), defaulted};
}

bool Parameters::has(const std::string& name) const { return entries_.count(name) != 0; }

const Parameters::Entry& Parameters::entry(const std::string& name) const {
  auto it = entries_.find(name);
  if (it == entries_.end()) throw ParameterError(name, "parameter '" + name + "' is not set");
  return it->second;
}

namespace {
template <class T>
const T& get_as(const Parameters& p, const std::string& name, const char* type_name) {
  const auto& e = p.entry(name);
  if (const T* v = std::get_if<T>(&e.value)) return *v;
  throw ParameterError(name, "parameter '" + name + "' is not a " + type_name + " (found " +
                                 to_string(e.value) + ")");
}
}  // namespace

double Parameters::real(const std::string& name) const {
  const auto& e = entry(name);
  if (const auto* i = std::get_if<std::int64_t>(&e.value)) return static_cast<double>(*i);
  return get_as<double>(*this, name, "real");
}
std::int64_t Parameters::integer(const std::string& name) const {
  return get_as<std::int64_t>(*this, name, "integer");
}
bool Parameters::boolean(const std::string& name) const {
  return get_as<bool>(*this, name, "bool");
}
const std::string& Parameters::string(const std::string& name) const {
  return get_as<std::string>(*this, name, "string");
}
const std::vector<double>& Parameters::reals(const std::string& name) const {
  return get_as<std::vector<double>>(*this, name, "real list");
}
const std::vector<std::string>& Parameters::strings(const std::string& name) const {
  return get_as<std::vector<std::string>>(*this, name, "string list");
}

std::vector<double> Parameters::reals_for(const std::string& name, std::size_t n) const {
  const auto& e = entry(name);
  if (const auto* d = std::get_if<double>(&e.value)) return std::vector<double>(n, *d);
  const auto& v = reals(name);
  if (v.size() == 1) return std::vector<double>(n, v[0]);
  if (v.size() != n)
    throw ParameterError(name, "'" + name + "' has " + std::to_string(v.size()) +
                                   " values; expected 1 or " + std::to_string(n) +
                                   " (one per joint)");
  return v;
}

namespace {
std::string check_number(const ParamSpec& spec, double v) {
  if (!std::isfinite(v)) return "value " + format_number(v) + " is not finite";
  if ((spec.min && v < *spec.min) || (spec.max && v > *spec.max)) {
    // Built with append() rather than a chain of operator+ (GCC 12 -Wrestrict false positive).
    std::string allowed = "[";
    allowed.append(spec.min ? format_number(*spec.min) : std::string("-inf")).append(", ");
    allowed.append(spec.max ? format_number(*spec.max) : std::string("inf")).append("]");
    if (!spec.unit.empty()) allowed.append(" ").append(spec.unit);
    return out_of_range_message(format_number(v), allowed);
  }
  return {};
}
std::string allowed_list(const std::vector<std::string>& allowed) {
  std::string out;
  for (const auto& a : allowed) out += (out.empty() ? "" : ", ") + a;
  return out;
}
}  // namespace

std::string check_value(const ParamSpec& spec, const Value& value) {
  const std::string found = " (found " + to_string(value) + ")";
  switch (spec.type) {
    case ParamType::kReal: {
      if (const auto* i = std::get_if<std::int64_t>(&value))
        return check_number(spec, static_cast<double>(*i));
      if (const auto* d = std::get_if<double>(&value)) return check_number(spec, *d);
      return "expected a real number" + found;
    }
    case ParamType::kInteger: {
      if (const auto* i = std::get_if<std::int64_t>(&value))
        return check_number(spec, static_cast<double>(*i));
      return "expected an integer" + found;
    }
    case ParamType::kBool:
      if (std::holds_alternative<bool>(value)) return {};
      return "expected true or false" + found;
    case ParamType::kString:
    case ParamType::kPath:
    case ParamType::kEnum: {
      const auto* s = std::get_if<std::string>(&value);
      if (!s) return std::string("expected a ") + to_string(spec.type) + found;
      if (spec.type == ParamType::kPath && s->empty()) return "expected a non-empty path";
      if (!spec.allowed.empty()) {
        for (const auto& a : spec.allowed)
          if (a == *s) return {};
        return "value '" + *s + "' is not allowed; allowed: " + allowed_list(spec.allowed);
      }
      return {};
    }
    case ParamType::kRealList: {
      if (const auto* d = std::get_if<double>(&value)) return check_number(spec, *d);
      if (const auto* i = std::get_if<std::int64_t>(&value))
        return check_number(spec, static_cast<double>(*i));
      const auto* v = std::get_if<std::vector<double>>(&value);
      if (!v) return "expected a number or a list of numbers" + found;
      for (std::size_t k = 0; k < v->size(); ++k) {
        auto why = check_number(spec, (*v)[k]);
        if (!why.empty()) return "element " + std::to_string(k) + ": " + why;
      }
      return {};
    }
    case ParamType::kStringList: {
      const auto* v = std::get_if<std::vector<std::string>>(&value);
      if (!v) return "expected a list of strings" + found;
      if (!spec.allowed.empty()) {
        for (const auto& s : *v) {
          bool ok = false;
          for (const auto& a : spec.allowed) ok = ok || a == s;
          if (!ok)
            return "value '" + s + "' is not allowed; allowed: " + allowed_list(spec.allowed);
        }
      }
      return {};
    }
  }
  return "unknown parameter type";
}

Parameters complete(const Schema& schema, Parameters given, const std::string& key_prefix) {
  std::vector<Diagnostic> problems;
  Parameters out;
  for (const auto& [name, e] : given.entries()) {
    const ParamSpec* spec = schema.find(name);
    if (!spec) {
      std::string known;
      for (const auto& p : schema.params()) known += (known.empty() ? "" : ", ") + p.name;
      problems.push_back({e.mark, key_prefix + name, "unknown parameter; known: " + known});
      continue;
    }
    auto why = check_value(*spec, e.value);
    if (!why.empty()) {
      problems.push_back({e.mark, key_prefix + name, why});
      continue;
    }
    Value v = e.value;
    // Normalise numbers so that plugins read exactly the declared type.
    if (spec->type == ParamType::kReal) {
      if (const auto* i = std::get_if<std::int64_t>(&v)) v = static_cast<double>(*i);
    } else if (spec->type == ParamType::kRealList) {
      if (const auto* i = std::get_if<std::int64_t>(&v))
        v = std::vector<double>{double(*i)};
      else if (const auto* d = std::get_if<double>(&v))
        v = std::vector<double>{*d};
    }
    out.set(name, std::move(v), e.mark, e.defaulted);
  }
  for (const auto& spec : schema.params()) {
    if (out.has(spec.name) || given.has(spec.name)) continue;
    if (spec.required()) {
      problems.push_back({{},
                          key_prefix + spec.name,
                          std::string("required parameter is missing (") + to_string(spec.type) +
                              ": " + spec.doc + ")"});
      continue;
    }
    out.set(spec.name, spec.default_value, {}, true);
  }
  if (!problems.empty()) throw InputError(std::move(problems));
  return out;
}

}  // namespace simtune
