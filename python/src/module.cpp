// simtune._simtune: the compiled part of the Python module (docs/python.md), a thin layer over
// the study API (simtune/study_api.hpp). Results cross as Python dicts, lists and numpy arrays;
// the pure-Python package (python/simtune/) turns them into the typed classes users see. The GIL
// is released while specs load, studies run and episodes run; a run's progress callback and its
// check for Ctrl-C take it back for as long as they need it.
#include <pybind11/eval.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "simtune/study_api.hpp"
#include "simtune/version.hpp"

namespace py = pybind11;
namespace api = simtune::api;

namespace {

// JSON as Python objects: objects as dicts (key order kept), arrays as lists.
py::object to_python(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null:
      return py::none();
    case nlohmann::json::value_t::boolean:
      return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer:
      return py::int_(j.get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned:
      return py::int_(j.get<std::uint64_t>());
    case nlohmann::json::value_t::number_float:
      return py::float_(j.get<double>());
    case nlohmann::json::value_t::string:
      return py::str(j.get_ref<const std::string&>());
    case nlohmann::json::value_t::array: {
      py::list out;
      for (const auto& v : j) out.append(to_python(v));
      return out;
    }
    case nlohmann::json::value_t::object: {
      py::dict out;
      for (const auto& [k, v] : j.items()) out[py::str(k)] = to_python(v);
      return out;
    }
    default:
      return py::none();
  }
}

py::dict evaluation_dict(const api::Evaluation& e) {
  py::dict d;
  d["ok"] = e.ok;
  d["cost"] = e.cost;
  d["reason"] = e.reason;
  d["message"] = e.message;
  d["metrics"] = e.metrics;
  d["trial"] = e.trial;
  d["wall_seconds"] = e.wall_seconds;
  return d;
}

py::array_t<double> array_of(const std::vector<double>& v) {
  return py::array_t<double>(static_cast<py::ssize_t>(v.size()), v.data());
}

// A trace's columns in the order and with the names of a traces/*.csv file (write_trace_csv):
// time, then q, q_ref, qd and effort per channel, then telemetry, then extra signals. A name the
// file repeats (two controllers of a set reporting on one joint) is told apart as
// pandas.read_csv does: the second "a.e" is "a.e.1", the third "a.e.2".
py::dict trace_columns(const simtune::Trace& t) {
  py::dict out;
  std::map<std::string, int> seen;
  const auto put = [&](const std::string& name, const std::vector<double>& v) {
    const int n = seen[name]++;
    out[py::str(n == 0 ? name : name + "." + std::to_string(n))] = array_of(v);
  };
  put("time", t.time);
  for (std::size_t c = 0; c < t.channels.size(); ++c) {
    const std::string& n = t.channels[c];
    put(n + ".q", t.q[c]);
    put(n + ".q_ref", t.q_ref[c]);
    put(n + ".qd", t.qd[c]);
    put(n + ".effort", t.effort[c]);
  }
  for (std::size_t s = 0; s < t.telemetry_names.size(); ++s)
    put(t.telemetry_names[s], t.telemetry[s]);
  for (std::size_t s = 0; s < t.extra_names.size(); ++s) put(t.extra_names[s], t.extras[s]);
  return out;
}

std::vector<double> point_of(const py::handle& x) {
  // Any sequence of numbers (list, tuple, numpy array of any shape that flattens to 1-D).
  const auto arr = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(x);
  if (!arr) throw py::type_error("a point is a sequence of numbers");
  if (arr.ndim() != 1) throw py::value_error("a point is one-dimensional");
  return {arr.data(), arr.data() + arr.size()};
}

// The exception types, created in PYBIND11_MODULE and kept for the life of the process (a
// py::object here would be released after the interpreter is gone).
PyObject* spec_error_type = nullptr;
PyObject* run_error_type = nullptr;

// A located problem as a dict: file, line, column, key_path, message, and the text `simtune
// check` prints for it.
py::dict diagnostic_dict(const simtune::Diagnostic& d) {
  py::dict out;
  out["file"] = d.mark.file;
  out["line"] = d.mark.line;
  out["column"] = d.mark.column;
  out["key_path"] = d.key_path;
  out["message"] = d.message;
  out["text"] = d.str();
  return out;
}

void raise_input_error(const simtune::InputError& e) {
  py::list diagnostics;
  std::string text;
  for (const auto& d : e.diagnostics()) {
    diagnostics.append(diagnostic_dict(d));
    text += (text.empty() ? "" : "\n") + d.str();
  }
  if (text.empty()) text = e.what();
  py::object exc = py::reinterpret_borrow<py::object>(spec_error_type)(text, diagnostics);
  PyErr_SetObject(spec_error_type, exc.ptr());
}

struct Spec {
  api::StudySpec spec;
};

struct Problem {
  explicit Problem(api::StageProblem p) : problem(std::move(p)) {}
  api::StageProblem problem;
};

py::dict run_spec(const Spec& s, const std::string& out, std::size_t jobs,
                  std::optional<std::uint64_t> seed, bool resume, bool traces, bool print_progress,
                  const py::object& progress) {
  api::RunRequest request;
  request.out_dir = out;
  request.jobs = jobs;
  request.seed = seed;
  request.resume = resume;
  request.write_traces = traces;
  request.print_progress = print_progress;
  // An exception raised by the callback or by a signal handler (KeyboardInterrupt on Ctrl-C)
  // stops the run at the next trial boundary and is raised again once the run has stopped.
  std::optional<py::error_already_set> pending;
  request.on_progress = [&](const std::string& line) {
    py::gil_scoped_acquire gil;
    if (pending || progress.is_none()) return;
    try {
      progress(line);
    } catch (py::error_already_set& e) {
      pending.emplace(std::move(e));
    }
  };
  request.stop_requested = [&]() {
    py::gil_scoped_acquire gil;
    if (pending) return true;
    if (PyErr_CheckSignals() != 0) {
      pending.emplace();  // fetches the error the handler raised
      return true;
    }
    return false;
  };
  api::RunResult result;
  try {
    py::gil_scoped_release release;
    result = s.spec.run(request);
  } catch (const api::RunStopped&) {
    if (pending) {
      py::error_already_set e = *pending;
      pending.reset();
      throw e;
    }
    throw;
  }
  py::dict d;
  d["summary"] = to_python(result.summary);
  d["had_failures"] = result.had_failures;
  d["out_dir"] = result.out_dir.string();
  return d;
}

}  // namespace

PYBIND11_MODULE(_simtune, m) {
  m.doc() = "simtune's compiled core: the study API (simtune/study_api.hpp) for Python";
  m.attr("__version__") = std::string(simtune::kVersion);
  m.attr("abi_version") = static_cast<int>(simtune::kAbiVersion);

  // SpecError(text, diagnostics) and RunError are defined here so that the C++ side can raise
  // them; the package re-exports them.
  py::object builtins = py::module_::import("builtins");
  py::dict ns;
  ns["__builtins__"] = builtins;
  py::exec(R"(
class SpecError(ValueError):
    """Bad input: every problem found, each with file, line, column and key path."""
    def __init__(self, text, diagnostics=()):
        super().__init__(text)
        self.diagnostics = list(diagnostics)

class RunError(RuntimeError):
    """A study, problem or episode that stopped on a failure that is not bad input."""
)",
           ns);
  ns["SpecError"].attr("__module__") = "simtune";
  ns["RunError"].attr("__module__") = "simtune";
  m.attr("SpecError") = ns["SpecError"];
  m.attr("RunError") = ns["RunError"];
  spec_error_type = py::object(ns["SpecError"]).release().ptr();
  run_error_type = py::object(ns["RunError"]).release().ptr();
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const simtune::InputError& e) {
      raise_input_error(e);
    } catch (const simtune::RuntimeFailure& e) {
      PyErr_SetString(run_error_type, e.what());
    }
  });

  py::class_<api::Plugins>(m, "Plugins")
      .def(py::init([](std::vector<std::string> paths, bool use_environment, bool allow_unsafe) {
             api::PluginSearch search;
             search.paths = std::move(paths);
             search.use_environment = use_environment;
             search.allow_unsafe = allow_unsafe;
             py::gil_scoped_release release;
             return api::Plugins(search);
           }),
           py::arg("paths") = std::vector<std::string>{}, py::arg("use_environment") = true,
           py::arg("allow_unsafe") = false)
      .def("list", [](const api::Plugins& p) { return to_python(p.list()); })
      .def(
          "describe",
          [](const api::Plugins& p, const std::string& name) {
            nlohmann::json out;
            {
              py::gil_scoped_release release;
              out = p.describe(name);
            }
            return to_python(out);
          },
          py::arg("name"))
      .def("search_dirs", [](const api::Plugins& p) { return to_python(p.search_dirs()); })
      .def("problems", [](const api::Plugins& p) { return to_python(p.problems()); });

  py::class_<Spec>(m, "Spec")
      .def_property_readonly("name", [](const Spec& s) { return s.spec.name(); })
      .def_property_readonly("seed", [](const Spec& s) { return s.spec.seed(); })
      .def_property_readonly("hash", [](const Spec& s) { return s.spec.hash(); })
      .def_property_readonly("file", [](const Spec& s) { return s.spec.file().string(); })
      .def("sets", [](const Spec& s) { return s.spec.sets(); })
      .def("joints",
           [](const Spec& s) {
             py::gil_scoped_release release;
             return s.spec.joints();
           })
      .def("stages", [](const Spec& s) { return to_python(s.spec.stages()); })
      .def("run", &run_spec, py::arg("out"), py::arg("jobs"), py::arg("seed"), py::arg("resume"),
           py::arg("traces"), py::arg("print_progress"), py::arg("progress"))
      .def(
          "episode",
          [](const Spec& s, const std::string& set, std::optional<std::uint64_t> seed,
             bool calibrate) {
            std::optional<api::EpisodeRecord> rec;
            {
              py::gil_scoped_release release;
              rec = s.spec.episode(set, seed, calibrate);
            }
            py::dict d = evaluation_dict(rec->outcome);
            d["trace"] = trace_columns(rec->trace);
            return d;
          },
          py::arg("set"), py::arg("seed"), py::arg("calibrate"))
      .def(
          "problem",
          [](const Spec& s, std::optional<std::size_t> stage, const std::string& joint,
             const std::string& out, bool resume, std::optional<std::uint64_t> seed) {
            api::ProblemOptions options;
            options.out_dir = out;
            options.resume = resume;
            options.seed = seed;
            py::gil_scoped_release release;
            return std::make_unique<Problem>(s.spec.problem(stage, joint, options));
          },
          py::arg("stage"), py::arg("joint"), py::arg("out"), py::arg("resume"), py::arg("seed"));

  m.def(
      "load_spec",
      [](const std::string& file, const api::Plugins& plugins) {
        py::gil_scoped_release release;
        return Spec{api::StudySpec::load(file, plugins)};
      },
      py::arg("file"), py::arg("plugins"));
  m.def(
      "parse_spec",
      [](const std::string& text, const std::string& file, const api::Plugins& plugins) {
        py::gil_scoped_release release;
        return Spec{api::StudySpec::parse(text, file, plugins)};
      },
      py::arg("text"), py::arg("file"), py::arg("plugins"));

  py::class_<Problem>(m, "Problem")
      .def_property_readonly("dimensions",
                             [](const Problem& p) {
                               py::list out;
                               for (const auto& d : p.problem.dimensions())
                                 out.append(py::make_tuple(d.name, d.lower, d.upper, d.log));
                               return out;
                             })
      .def_property_readonly("initial_point",
                             [](const Problem& p) { return p.problem.initial_point(); })
      .def_property_readonly("stage_index",
                             [](const Problem& p) { return p.problem.stage_index(); })
      .def_property_readonly("joint", [](const Problem& p) { return p.problem.joint(); })
      .def_property_readonly("controller_set",
                             [](const Problem& p) { return p.problem.controller_set(); })
      .def_property_readonly("seeded_from",
                             [](const Problem& p) { return to_python(p.problem.seeded_from()); })
      .def_property_readonly("evaluations",
                             [](const Problem& p) { return p.problem.evaluations(); })
      .def(
          "evaluate",
          [](Problem& p, const py::handle& x) {
            const std::vector<double> point = point_of(x);
            api::Evaluation e;
            try {
              py::gil_scoped_release release;
              e = p.problem.evaluate(point);
            } catch (const std::invalid_argument& err) {
              throw py::value_error(err.what());
            }
            return evaluation_dict(e);
          },
          py::arg("x"))
      .def(
          "evaluate_batch",
          [](Problem& p, const py::iterable& xs, std::size_t jobs) {
            std::vector<std::vector<double>> points;
            for (const auto& x : xs) points.push_back(point_of(x));
            std::vector<api::Evaluation> es;
            try {
              py::gil_scoped_release release;
              es = p.problem.evaluate_batch(points, jobs);
            } catch (const std::invalid_argument& err) {
              throw py::value_error(err.what());
            }
            py::list out;
            for (const auto& e : es) out.append(evaluation_dict(e));
            return out;
          },
          py::arg("xs"), py::arg("jobs"));
}
