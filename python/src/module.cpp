// python/src/module.cpp — `facet._facet`, the library's doors for Python (pybind11). Every
// function here only converts arguments and calls the library: the BRDFs are the closed value
// type of bsdf.h built by brdf_of, the per-row rules are the CSV contract's (brdf_batch.h), the
// checks, fit and render are the CLI's own calls — so the floats are the CLI's, bit for bit
// (tests/python/test_facet.py compares them).
//
// Batches release the GIL and run over oneTBB in chunks; every row is computed on its own, so the
// results do not depend on the thread count. A bad row raises ValueError naming the argument and
// the first bad row (the smallest index, whatever the threads met first).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <limits>
#include <memory>
#include <optional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "arrays.h"
#include "facet/analysis/brdf_batch.h"
#include "facet/analysis/fit.h"
#include "facet/bsdf/glsl_brdf.h"
#include "facet/analysis/verify.h"
#include "facet/bsdf/conversions.h"
#include "facet/bsdf/diffuse.h"
#include "facet/bsdf/fresnel.h"
#include "facet/bsdf/gtr.h"
#include "facet/bsdf/smith.h"
#include "facet/error.h"
#include "facet/file.h"
#include "facet/progress.h"
#include "facet/math/shortest.h"
#include "facet/render/job.h"
#include "facet/scene/material_spec.h"

namespace py = pybind11;
using facet::py_arrays::common_rows;
using facet::py_arrays::Rows;

namespace facet {
namespace {

// ---- JSON <-> Python ---------------------------------------------------------------------------

nlohmann::json to_json(const py::handle& o, const std::string& where) {
  if (o.is_none()) return nullptr;
  if (py::isinstance<py::bool_>(o)) return o.cast<bool>();
  if (py::isinstance<py::int_>(o)) return o.cast<int64_t>();
  if (py::isinstance<py::float_>(o) || py::hasattr(o, "__float__")) {
    if (py::isinstance<py::str>(o)) return o.cast<std::string>();
    return py::float_(py::reinterpret_borrow<py::object>(o)).cast<double>();
  }
  if (py::isinstance<py::str>(o)) return o.cast<std::string>();
  if (py::isinstance<py::dict>(o)) {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& [k, v] : o.cast<py::dict>()) j[py::str(k).cast<std::string>()] = to_json(v, where);
    return j;
  }
  if (py::isinstance<py::sequence>(o)) {
    nlohmann::json j = nlohmann::json::array();
    for (const auto& v : o.cast<py::sequence>()) j.push_back(to_json(v, where));
    return j;
  }
  throw py::type_error(fmt::format("{}: cannot represent a {} in JSON", where, std::string(py::str(o.get_type()))));
}

py::object from_json(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null: return py::none();
    case nlohmann::json::value_t::boolean: return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer:
    case nlohmann::json::value_t::number_unsigned: return py::int_(j.get<int64_t>());
    case nlohmann::json::value_t::number_float: return py::float_(j.get<double>());
    case nlohmann::json::value_t::string: return py::str(j.get<std::string>());
    case nlohmann::json::value_t::array: {
      py::list l;
      for (const auto& v : j) l.append(from_json(v));
      return l;
    }
    case nlohmann::json::value_t::object: {
      py::dict d;
      for (const auto& [k, v] : j.items()) d[py::str(k)] = from_json(v);
      return d;
    }
    default: return py::none();
  }
}

// ---- materials ---------------------------------------------------------------------------------

// facet.Material: a MaterialSpec and its BRDF, built once (energy tables looked up once).
struct PyMaterial {
  MaterialSpec spec;
  std::shared_ptr<const AnyBrdf> brdf;

  explicit PyMaterial(MaterialSpec s) : spec(std::move(s)), brdf(std::make_shared<const AnyBrdf>(brdf_of(spec))) {}
};

// facet.Measured: a MERL table (35 MB) or an RGL tensor file (bsdf/rgl.h), shared by the
// Materials and batches that use it.
struct PyMeasured {
  std::shared_ptr<const MerlBrdf> merl;
  std::shared_ptr<const RglBrdf> rgl;
  std::string name;
  std::shared_ptr<const AnyBrdf> brdf;

  PyMeasured(std::shared_ptr<const MerlBrdf> m, std::string n)
      : merl(std::move(m)), name(std::move(n)), brdf(std::make_shared<const AnyBrdf>(merl.get())) {}
  PyMeasured(std::shared_ptr<const RglBrdf> r, std::string n)
      : rgl(std::move(r)), name(std::move(n)), brdf(std::make_shared<const AnyBrdf>(rgl.get())) {}
};

// facet.Brdf: a BRDF Explorer .brdf file (bsdf/file_brdf.h): its GLSL for eval and albedo, its
// table for sample and pdf.
struct PyBrdfFile {
  std::shared_ptr<const FileBrdf> file;
  std::shared_ptr<const AnyBrdf> brdf;
  explicit PyBrdfFile(std::shared_ptr<const FileBrdf> f) : file(std::move(f)), brdf(std::make_shared<const AnyBrdf>(file.get())) {}
};

BrdfOptions options_of(const std::string& model, bool g_remap) {
  const auto m = parse_model(model);
  if (!m) throw InputError(fmt::format("model: '{}' is unknown (disney2012 or principled)", model));
  return {*m, g_remap};
}

// Keyword arguments or a dict as the JSON form; baseColor may be one grey value.
nlohmann::json material_json(const py::handle& kw) {
  nlohmann::json j = to_json(kw, "facet.Material");
  if (!j.is_object()) throw py::type_error("facet.Material: expected keyword arguments or a dict");
  if (j.contains("baseColor") && j["baseColor"].is_number()) {
    const double v = j["baseColor"].get<double>();
    j["baseColor"] = {v, v, v};
  }
  // OpenPBR's colours (model="openpbr") may be one grey value too.
  if (j.contains("model") && j["model"] == "openpbr")
    for (const OpenPbrParam& p : openpbr_params()) {
      const std::string name(p.name);
      if (p.kind == OpenPbrKind::color && j.contains(name) && j[name].is_number()) {
        const double v = j[name].get<double>();
        j[name] = {v, v, v};
      }
    }
  return j;
}

// What a batch evaluates: one BRDF for every row, or one per row.
struct Bsdfs {
  std::vector<std::shared_ptr<const AnyBrdf>> keep;  // owners
  std::vector<AnyBrdf> owned;                        // per row, built here (a structured array)
  std::vector<const AnyBrdf*> rows;                  // one, or one per row
  py::ssize_t count() const { return py::ssize_t(rows.size()); }
  const AnyBrdf& at(py::ssize_t i) const { return *rows[rows.size() == 1 ? 0 : size_t(i)]; }
};

// A structured array's materials: fields named as the CSV columns (baseColor_r, ..., clearcoatGloss;
// missing ones take the Disney defaults), built in parallel.
void structured_materials(const py::array& a, const BrdfOptions& options, Bsdfs& out) {
  if (a.ndim() != 1) throw py::value_error("material: a structured array of materials must be 1-D");
  const py::ssize_t n = a.shape(0);
  std::vector<DisneyMaterial> mats(static_cast<size_t>(n));
  const py::dict fields = a.dtype().attr("fields");
  for (const auto& [key, v] : fields) {
    const std::string name = py::str(key);
    const auto param = param_from_name(name);
    const auto extras = extra_material_fields();
    const bool extra = std::find(extras.begin(), extras.end(), std::string_view(name)) != extras.end();
    if (!param && !extra) {
      std::string known;
      for (MaterialParam p : all_params()) known += fmt::format("{}{}", known.empty() ? "" : ", ", param_name(p));
      for (std::string_view e : extras) known += fmt::format(", {}", e);
      throw py::value_error(fmt::format("material: field '{}' is not a material parameter (known: {})", name, known));
    }
    const Rows col(a[py::str(name)], "material field", 1);
    for (py::ssize_t i = 0; i < n; ++i) {
      const float x = col.value(i);
      if (extra) {
        if (const std::string e = set_extra_material_field(mats[size_t(i)], name, x); !e.empty())
          throw py::value_error(fmt::format("material['{}'][{}]: {}", name, i, e));
        continue;
      }
      if (!(x >= 0.0f && x <= 1.0f))
        throw py::value_error(fmt::format("material['{}'][{}] = {} is out of range [0, 1]", name, i, x));
      set_param(mats[size_t(i)], *param, x);
    }
  }
  // A transmissive row (specTrans, a thin sheet's diffTrans) is the BSDF, as in a scene.
  for (py::ssize_t i = 0; i < n; ++i)
    if (options.model == Model::disney2012 && is_transmissive(mats[size_t(i)]))
      throw py::value_error(fmt::format("material row {}: specTrans/diffTrans need model='principled' (disney2012 has no transmission)", i));
  out.owned.resize(size_t(n));
  py::gil_scoped_release release;
  tbb::parallel_for(tbb::blocked_range<size_t>(0, size_t(n), 256), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t i = r.begin(); i != r.end(); ++i)
      out.owned[i] = is_transmissive(mats[i]) ? AnyBrdf(std::make_shared<const TransmissiveBsdf>(mats[i], options))
                                              : AnyBrdf(DisneyBrdf(mats[i], options));
  });
  for (const AnyBrdf& b : out.owned) out.rows.push_back(&b);
}

// The BSDF of a facet.Material or facet.Measured; null for anything else.
std::shared_ptr<const AnyBrdf> shared_brdf(const py::handle& m) {
  if (py::isinstance<PyMaterial>(m)) return m.cast<const PyMaterial&>().brdf;
  if (py::isinstance<PyMeasured>(m)) return m.cast<const PyMeasured&>().brdf;
  if (py::isinstance<PyBrdfFile>(m)) return m.cast<const PyBrdfFile&>().brdf;
  return nullptr;
}

Bsdfs bsdfs_of(const py::handle& m, const BrdfOptions& options) {
  Bsdfs out;
  if (auto one = shared_brdf(m)) {
    out.rows.push_back(one.get()), out.keep.push_back(std::move(one));
  } else if (py::isinstance<py::array>(m) && py::array(py::reinterpret_borrow<py::object>(m)).dtype().kind() == 'V') {
    structured_materials(py::reinterpret_borrow<py::array>(m), options, out);
  } else if (py::isinstance<py::sequence>(m) && !py::isinstance<py::str>(m)) {
    for (const auto& item : m.cast<py::sequence>()) {
      auto b = shared_brdf(item);
      if (!b) throw py::type_error("material: a sequence of materials must hold facet.Material, facet.Measured or facet.Brdf objects");
      out.rows.push_back(b.get()), out.keep.push_back(std::move(b));
    }
    if (out.rows.empty()) throw py::value_error("material: an empty sequence of materials");
  } else {
    throw py::type_error("material: expected a facet.Material, a facet.Measured, a sequence of them, or a structured array "
                         "of material parameters (facet.material_array)");
  }
  return out;
}

// ---- batches -----------------------------------------------------------------------------------

void check_threads(int threads) {
  if (threads < 0) throw py::value_error(fmt::format("threads = {} must be >= 0 (0: all cores)", threads));
}

// Runs work(cancel) with the GIL released on a thread of its own, while this thread runs Python's
// signal handlers every 20 ms (taking the GIL for each): Ctrl-C sets `cancel`, the work throws
// Cancelled where it polls it (progress.h), and the KeyboardInterrupt is raised here. Work that
// ends before the first poll costs a thread's start and a notification, no wait.
template <typename Fn>
void interruptible(const Fn& work) {
  std::atomic<bool> cancel{false};
  std::exception_ptr failure;
  bool interrupted = false;
  {
    py::gil_scoped_release release;
    std::mutex mutex;
    std::condition_variable finished;
    bool done = false;
    std::thread worker([&] {
      try {
        work(cancel);
      } catch (const Cancelled&) {
      } catch (...) {
        failure = std::current_exception();
      }
      std::lock_guard<std::mutex> lock(mutex);
      done = true;
      finished.notify_one();
    });
    std::unique_lock<std::mutex> lock(mutex);
    while (!finished.wait_for(lock, std::chrono::milliseconds(20), [&] { return done; })) {
      if (interrupted) continue;
      lock.unlock();
      {
        py::gil_scoped_acquire gil;
        if (PyErr_CheckSignals() != 0) interrupted = true, cancel = true;
      }
      lock.lock();
    }
    lock.unlock();
    worker.join();
  }
  if (interrupted) throw py::error_already_set();  // the KeyboardInterrupt PyErr_CheckSignals set
  if (failure) std::rethrow_exception(failure);
}

// Batches this long (rows × cost per row, in evaluations) run interruptible; shorter ones on the
// calling thread (a thread's start, ~30 µs, would be most of a small call).
constexpr double kInterruptibleWork = 1e6;

// fn(begin, end) over chunks of the rows, GIL released, over oneTBB on `threads` threads (0: all);
// `row_cost`: evaluations per row (an albedo row's samples), for the interruptible threshold.
// `cancel_out`, when given, receives the flag the rows' own long loops poll.
template <typename Fn>
void for_ranges(py::ssize_t n, int threads, const Fn& fn, double row_cost = 1, const std::atomic<bool>** cancel_out = nullptr) {
  check_threads(threads);
  auto run = [&](const std::atomic<bool>* cancel) {
    if (cancel_out) *cancel_out = cancel;
    tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<py::ssize_t>(0, n, 1024), [&](const tbb::blocked_range<py::ssize_t>& r) {
        throw_if_cancelled(cancel);
        fn(r.begin(), r.end());
      });
    });
  };
  if (double(n) * row_cost < kInterruptibleWork) {
    py::gil_scoped_release release;
    run(nullptr);
  } else {
    interruptible([&](const std::atomic<bool>& cancel) { run(&cancel); });
  }
}

// fn(i) for every row, as for_ranges.
template <typename Fn>
void for_rows(py::ssize_t n, int threads, const Fn& fn, double row_cost = 1, const std::atomic<bool>** cancel_out = nullptr) {
  for_ranges(
      n, threads,
      [&](py::ssize_t begin, py::ssize_t end) {
        for (py::ssize_t i = begin; i != end; ++i) fn(i);
      },
      row_cost, cancel_out);
}

// The first bad row of a batch, whichever thread found it.
struct FirstBad {
  std::atomic<py::ssize_t> row{std::numeric_limits<py::ssize_t>::max()};
  void note(py::ssize_t i) {
    py::ssize_t cur = row.load();
    while (i < cur && !row.compare_exchange_weak(cur, i)) {}
  }
  bool any() const { return row.load() != std::numeric_limits<py::ssize_t>::max(); }
};

// The rows of a batch of direction pairs (wo, wi): each chunk of kChunk rows first checks and
// renormalises its directions (contract_direction) into small arrays, then calls
// fn(brdf, i, wo, wi) on the valid rows with the concrete BRDF (AnyBrdf::visit: once per chunk
// when one BRDF serves every row). The two passes keep the renormalisation off each evaluation's
// critical path (docs/python.md, "Speed").
template <typename Fn>
void for_direction_pairs(const Bsdfs& bsdfs, const Rows& first, const Rows& second, py::ssize_t n, int threads,
                         FirstBad& bad, const Fn& fn) {
  constexpr py::ssize_t kChunk = 256;
  for_ranges(n, threads, [&](py::ssize_t begin, py::ssize_t end) {
    Vec3 a[kChunk], b[kChunk];
    bool ok[kChunk];
    for (py::ssize_t s = begin; s < end; s += kChunk) {
      const py::ssize_t e = std::min(end, s + kChunk);
      for (py::ssize_t i = s; i < e; ++i) {
        const auto x = contract_direction(first.vec3(i)), y = contract_direction(second.vec3(i));
        ok[i - s] = x && y;
        a[i - s] = x.value_or(Vec3{}), b[i - s] = y.value_or(Vec3{});
        if (!ok[i - s]) bad.note(i);
      }
      if (bsdfs.rows.size() == 1) {
        bsdfs.rows[0]->visit([&](const auto& brdf) {
          for (py::ssize_t i = s; i < e; ++i)
            if (ok[i - s]) fn(brdf, i, a[i - s], b[i - s]);
        });
      } else {
        for (py::ssize_t i = s; i < e; ++i)
          if (ok[i - s]) bsdfs.at(i).visit([&](const auto& brdf) { fn(brdf, i, a[i - s], b[i - s]); });
      }
    }
  });
}

Vec3 direction_or_throw(const Rows& r, py::ssize_t i) {
  const Vec3 w = r.vec3(i);
  if (const auto u = contract_direction(w)) return *u;
  throw py::value_error(fmt::format("{}[{}] = ({}, {}, {}) is not a unit vector (length {})", r.name(),
                                    r.broadcast() ? 0 : i, w.x, w.y, w.z, length(w)));
}

// Checks the directions of the first bad row again, with the GIL held, to raise its error.
void raise_first_bad(const FirstBad& bad, std::initializer_list<const Rows*> dirs, const Rows* u = nullptr) {
  if (!bad.any()) return;
  const py::ssize_t i = bad.row.load();
  for (const Rows* d : dirs) direction_or_throw(*d, i);
  if (u) {
    for (int c = 0; c < 3; ++c) {
      const float x = u->value(i, c);
      if (!(x >= 0.0f && x < 1.0f))
        throw py::value_error(fmt::format("{}[{}] = ({}, {}, {}): u{} = {} is out of range [0, 1)", u->name(), u->broadcast() ? 0 : i,
                                          u->value(i, 0), u->value(i, 1), u->value(i, 2), c + 1, x));
    }
  }
  throw py::value_error(fmt::format("row {} is invalid", i));
}

py::array_t<float> new_array(py::ssize_t n, py::ssize_t width) {
  if (width == 1) return py::array_t<float>(std::vector<py::ssize_t>{n});
  return py::array_t<float>(std::vector<py::ssize_t>{n, width});
}

// eval and pdf: `width` floats per row from fn(brdf, wo, wi, out) over the direction pairs.
template <typename Fn>
py::array_t<float> pair_batch(const py::object& material, const py::object& wo_in, const py::object& wi_in,
                              const std::string& model, bool g_remap, int threads, py::ssize_t width, const Fn& fn) {
  const Bsdfs b = bsdfs_of(material, options_of(model, g_remap));
  const Rows wo(wo_in, "wo", 3), wi(wi_in, "wi", 3);
  const py::ssize_t n = common_rows({b.count(), wo.rows(), wi.rows()}, {"material", "wo", "wi"});
  auto out = new_array(n, width);
  float* o = out.mutable_data();
  FirstBad bad;
  for_direction_pairs(b, wo, wi, n, threads, bad,
                      [o, width, &fn](const auto& brdf, py::ssize_t i, Vec3 a, Vec3 c) { fn(brdf, a, c, o + width * i); });
  raise_first_bad(bad, {&wo, &wi});
  return out;
}

// f of a .brdf file's GLSL at the rows' (wo, wi) into out (3 floats a row): one batch, the rows
// whose directions are not unit left as they are (raise_first_bad reports them).
void eval_file_exact(const FileBrdf& file, const std::vector<Vec3>& wo, const std::vector<Vec3>& wi, const std::vector<char>& ok, float* out) {
  std::vector<Vec3> a, b;
  std::vector<size_t> at;
  for (size_t i = 0; i < wo.size(); ++i)
    if (ok[i]) a.push_back(wo[i]), b.push_back(wi[i]), at.push_back(i);
  std::vector<Rgb> f(a.size());
  file.eval_exact(a, b, f);
  for (size_t k = 0; k < at.size(); ++k) out[3 * at[k]] = f[k].r, out[3 * at[k] + 1] = f[k].g, out[3 * at[k] + 2] = f[k].b;
}

py::array_t<float> eval(const py::object& material, const py::object& wo_in, const py::object& wi_in,
                        const std::string& model, bool g_remap, int threads) {
  if (py::isinstance<PyBrdfFile>(material)) {  // the GLSL itself, in one batch
    const FileBrdf& file = *material.cast<const PyBrdfFile&>().file;
    const Rows wo(wo_in, "wo", 3), wi(wi_in, "wi", 3);
    const py::ssize_t n = common_rows({1, wo.rows(), wi.rows()}, {"material", "wo", "wi"});
    std::vector<Vec3> a(static_cast<size_t>(n)), b(static_cast<size_t>(n));
    std::vector<char> ok(static_cast<size_t>(n));
    FirstBad bad;
    for (py::ssize_t i = 0; i < n; ++i) {
      const auto x = contract_direction(wo.vec3(i)), y = contract_direction(wi.vec3(i));
      ok[size_t(i)] = x && y;
      if (!ok[size_t(i)]) bad.note(i);
      a[size_t(i)] = x.value_or(Vec3{}), b[size_t(i)] = y.value_or(Vec3{});
    }
    raise_first_bad(bad, {&wo, &wi});
    auto out = new_array(n, 3);
    {
      py::gil_scoped_release release;
      eval_file_exact(file, a, b, ok, out.mutable_data());
    }
    return out;
  }
  return pair_batch(material, wo_in, wi_in, model, g_remap, threads, 3, [](const auto& brdf, Vec3 wo, Vec3 wi, float* o) {
    const Rgb f = brdf.eval(wo, wi);
    o[0] = f.r, o[1] = f.g, o[2] = f.b;
  });
}

py::array_t<float> pdf(const py::object& material, const py::object& wo_in, const py::object& wi_in,
                       const std::string& model, bool g_remap, int threads) {
  return pair_batch(material, wo_in, wi_in, model, g_remap, threads, 1,
                    [](const auto& brdf, Vec3 wo, Vec3 wi, float* o) { *o = brdf.pdf(wo, wi); });
}

py::tuple sample(const py::object& material, const py::object& wo_in, const py::object& u_in, const std::string& model,
                 bool g_remap, int threads) {
  const Bsdfs b = bsdfs_of(material, options_of(model, g_remap));
  const Rows wo(wo_in, "wo", 3), u(u_in, "u", 3);
  const py::ssize_t n = common_rows({b.count(), wo.rows(), u.rows()}, {"material", "wo", "u"});
  auto wi_out = new_array(n, 3), pdf_out = new_array(n, 1), w_out = new_array(n, 3);
  float *wi = wi_out.mutable_data(), *p = pdf_out.mutable_data(), *w = w_out.mutable_data();
  FirstBad bad;
  for_rows(n, threads, [&](py::ssize_t i) {
    const auto a = contract_direction(wo.vec3(i));
    const Vec3 uu = u.vec3(i);
    if (!a || !(uu.x >= 0 && uu.x < 1 && uu.y >= 0 && uu.y < 1 && uu.z >= 0 && uu.z < 1)) return bad.note(i);
    const BrdfSample s = contract_sample(b.at(i), *a, uu);
    wi[3 * i] = s.wi.x, wi[3 * i + 1] = s.wi.y, wi[3 * i + 2] = s.wi.z;
    p[i] = s.pdf;
    w[3 * i] = s.weight.r, w[3 * i + 1] = s.weight.g, w[3 * i + 2] = s.weight.b;
  });
  raise_first_bad(bad, {&wo}, &u);
  if (py::isinstance<PyBrdfFile>(material)) {  // the weight from the GLSL's f at the sampled wi
    const FileBrdf& file = *material.cast<const PyBrdfFile&>().file;
    std::vector<Vec3> a(static_cast<size_t>(n)), c(static_cast<size_t>(n));
    std::vector<char> ok(static_cast<size_t>(n));
    for (py::ssize_t i = 0; i < n; ++i) {
      a[size_t(i)] = *contract_direction(wo.vec3(i));
      c[size_t(i)] = {wi[3 * i], wi[3 * i + 1], wi[3 * i + 2]};
      ok[size_t(i)] = p[i] > 0;
    }
    std::vector<float> f(3 * size_t(n), 0.0f);
    {
      py::gil_scoped_release release;
      eval_file_exact(file, a, c, ok, f.data());
    }
    for (py::ssize_t i = 0; i < n; ++i)
      for (int k = 0; k < 3; ++k) w[3 * i + k] = ok[size_t(i)] ? f[size_t(3 * i + k)] * (std::abs(c[size_t(i)].z) / p[i]) : 0.0f;
  }
  return py::make_tuple(wi_out, pdf_out, w_out);
}

// A direction at polar angle acos(c) in the xz plane (φ = 0), as the plots build them (albedo's
// cos θo, the terms' cosines).
Vec3 dir_cos(float c) { return {std::sqrt(std::max(0.0f, 1.0f - c * c)), 0.0f, c}; }

py::tuple albedo(const py::object& material, const py::object& wo_in, int64_t samples, uint64_t seed,
                 const std::string& model, bool g_remap, int threads) {
  if (samples < 1) throw py::value_error(fmt::format("n = {} must be a positive sample count", samples));
  const Bsdfs b = bsdfs_of(material, options_of(model, g_remap));
  // A 1-D array (or a number) is cos θo, wo = (sin θo, 0, cos θo); otherwise N×3 directions.
  const py::array a = py::array::ensure(wo_in);
  std::optional<Rows> cos_rows, wo_rows;
  if (a && a.ndim() <= 1)
    cos_rows.emplace(wo_in, "cos_theta_o", 1);
  else
    wo_rows.emplace(wo_in, "wo", 3);
  const py::ssize_t rows = cos_rows ? cos_rows->rows() : wo_rows->rows();
  const py::ssize_t n = common_rows({b.count(), rows}, {"material", cos_rows ? "cos_theta_o" : "wo"});
  if (cos_rows)
    for (py::ssize_t i = 0; i < rows; ++i) {
      const float c = cos_rows->value(i);
      if (!(c >= 0.0f && c <= 1.0f))
        throw py::value_error(fmt::format("cos_theta_o[{}] = {} is out of range [0, 1]", i, c));
    }
  auto mean_out = new_array(n, 3), se_out = new_array(n, 3);
  float *m = mean_out.mutable_data(), *s = se_out.mutable_data();
  AlbedoBatch settings{samples, seed};
  FirstBad bad;
  for_rows(n, threads, [&](py::ssize_t i) {
    std::optional<Vec3> wo;
    if (cos_rows) {
      wo = contract_direction(dir_cos(cos_rows->value(i)));
    } else {
      wo = contract_direction(wo_rows->vec3(i));
    }
    if (!wo) return bad.note(i);
    const AlbedoEstimate e = contract_albedo(b.at(i), *wo, settings, i);
    m[3 * i] = e.mean.r, m[3 * i + 1] = e.mean.g, m[3 * i + 2] = e.mean.b;
    s[3 * i] = e.std_error.r, s[3 * i + 1] = e.std_error.g, s[3 * i + 2] = e.std_error.b;
  }, double(samples), &settings.cancel);
  if (wo_rows) raise_first_bad(bad, {&*wo_rows});
  return py::make_tuple(mean_out, se_out);
}

// ---- verify, fit, render -----------------------------------------------------------------------

py::dict material_row(const MaterialVerdict& v) {
  py::dict d;
  d["name"] = v.material.name;
  d["passed"] = v.passed;
  d["negative"] = v.pairs.negative;
  d["non_finite"] = v.pairs.non_finite;
  d["reciprocity"] = v.pairs.worst_reciprocity;
  d["albedo_max"] = v.albedo_max, d["albedo_max_se"] = v.albedo_max_se;
  d["albedo_max_cos"] = v.albedo_max_cos, d["albedo_max_phi_deg"] = v.albedo_max_phi;
  d["albedo_min"] = v.albedo_min, d["albedo_min_se"] = v.albedo_min_se;
  d["albedo_min_cos"] = v.albedo_min_cos, d["albedo_min_phi_deg"] = v.albedo_min_phi;
  d["coloured_max"] = v.coloured_max, d["coloured_max_se"] = v.coloured_max_se;
  d["energy_gain"] = v.energy_gain, d["energy_loss"] = v.energy_loss;
  d["chi2_min_p"] = v.chi2_min_p, d["chi2_message"] = v.chi2_message;
  d["norm_error"] = v.norm_error, d["norm_tolerance"] = v.norm_tolerance;
  return d;
}

py::dict verify(const std::string& model, bool g_remap, int64_t samples, int64_t pairs, int random_materials,
                uint64_t seed, int64_t furnace_samples, const py::object& measured, int threads,
                const std::vector<std::string>& only) {
  VerifyConfig cfg;
  const bool openpbr = model == "openpbr";
  if (openpbr && g_remap) throw py::value_error("g_remap is a Disney option; model='openpbr' has none");
  cfg.options = openpbr ? BrdfOptions{} : options_of(model, g_remap);
  if (samples < 1000) throw py::value_error(fmt::format("samples = {} must be at least 1000", samples));
  if (pairs < 1) throw py::value_error(fmt::format("pairs = {} must be positive", pairs));
  if (random_materials < 0) throw py::value_error(fmt::format("random_materials = {} must be >= 0", random_materials));
  if (furnace_samples < 0) throw py::value_error(fmt::format("furnace_samples = {} must be >= 0", furnace_samples));
  check_threads(threads);
  cfg.samples = samples, cfg.pairs = pairs, cfg.random_materials = random_materials, cfg.seed = seed;
  cfg.furnace_samples = furnace_samples, cfg.threads = threads;
  if (!only.empty()) {  // as `facet verify --only`
    if (!measured.is_none()) throw py::value_error("only selects rows of the model sweep, not of measured");
    if (openpbr) filter_rows_by_prefix(cfg, only);
    else select_rows_by_prefix(cfg, only);
  }
  VerifyReport report;
  if (!measured.is_none()) {
    if (!py::isinstance<PyMeasured>(measured)) throw py::type_error("measured: expected a facet.Measured");
    const PyMeasured& m = measured.cast<const PyMeasured&>();
    interruptible([&](const std::atomic<bool>& cancel) {
      cfg.cancel = &cancel;
      report = m.rgl ? run_verify_rgl(*m.rgl, m.name, cfg) : run_verify_measured(*m.merl, m.name, cfg);
    });
  } else {
    interruptible([&](const std::atomic<bool>& cancel) {
      cfg.cancel = &cancel;
      report = openpbr ? run_verify_openpbr(cfg) : run_verify(cfg);
    });
  }
  py::dict out;
  out["model"] = openpbr ? std::string("openpbr") : report.measured.empty() ? std::string(model_name(cfg.options.model)) : "measured";
  out["passed"] = report.passed;
  out["energy_conserving_model"] = report.energy_conserving_model;
  out["chi2_tests"] = report.chi2_tests, out["chi2_threshold"] = report.chi2_threshold;
  out["gains"] = report.gains, out["losses"] = report.losses;
  py::list rows;
  for (const MaterialVerdict& v : report.rows) {
    py::dict d = material_row(v);
    MaterialSpec spec{v.material.name, v.material.material, cfg.options, nullptr, nullptr, nullptr, nullptr};
    if (openpbr) {  // the sweep's own OpenPBR material of that name
      for (const OpenPbrNamed& n : openpbr_verify_materials(random_materials, seed))
        if (n.name == v.material.name) spec.openpbr = std::make_shared<const OpenPbrBrdf>(n.material);
    }
    d["material"] = report.measured.empty() ? py::cast(PyMaterial(spec)) : py::none();
    rows.append(d);
  }
  out["materials"] = rows;
  py::list furnace;
  for (const FurnaceRow& f : report.furnace) {
    py::dict d;
    d["name"] = f.name, d["phi_deg"] = f.phi_deg, d["inside"] = f.inside, d["passed"] = f.passed;
    d["cos_theta_o"] = cfg.furnace_cos, d["albedo"] = f.albedo, d["std_error"] = f.std_error;
    furnace.append(d);
  }
  out["furnace"] = furnace;
  return out;
}

// The bins of a fit's target: a Measured's valid bins, or a Material's or a Brdf's values at every
// bin centre (analysis/fit.h, fit_bins). `turn`: a Measured's bins turned about the normal too.
std::vector<FitBin> target_bins(const py::object& target, int bins, uint64_t seed, bool turn) {
  if (py::isinstance<PyMeasured>(target) && target.cast<const PyMeasured&>().rgl) {
    const std::shared_ptr<const AnyBrdf> b = target.cast<const PyMeasured&>().brdf;
    return fit_bins([b](std::span<const Vec3> wo, std::span<const Vec3> wi, std::span<Rgb> out) {
      for (size_t i = 0; i < out.size(); ++i) out[i] = b->eval(wo[i], wi[i]);
    }, bins, seed);
  }
  if (py::isinstance<PyMeasured>(target)) {
    std::vector<FitBin> v = fit_bins(*target.cast<const PyMeasured&>().merl, bins, seed);
    if (turn) rotate_about_normal(v, seed);
    return v;
  }
  if (py::isinstance<PyBrdfFile>(target)) {
    const std::shared_ptr<const FileBrdf> f = target.cast<const PyBrdfFile&>().file;
    return fit_bins([f](std::span<const Vec3> wo, std::span<const Vec3> wi, std::span<Rgb> out) { f->eval_exact(wo, wi, out); }, bins, seed);
  }
  if (py::isinstance<PyMaterial>(target)) {
    const std::shared_ptr<const AnyBrdf> b = target.cast<const PyMaterial&>().brdf;
    return fit_bins([b](std::span<const Vec3> wo, std::span<const Vec3> wi, std::span<Rgb> out) {
      for (size_t i = 0; i < out.size(); ++i) out[i] = b->eval(wo[i], wi[i]);
    }, bins, seed);
  }
  throw py::type_error("fit: the target must be a Measured, a Material or a Brdf");
}

std::string target_name(const py::object& target) {
  if (py::isinstance<PyMeasured>(target)) return target.cast<const PyMeasured&>().name;
  if (py::isinstance<PyBrdfFile>(target)) return target.cast<const PyBrdfFile&>().file->file().name;
  if (py::isinstance<PyMaterial>(target)) return target.cast<const PyMaterial&>().spec.name;
  return "?";
}

py::tuple fit(const py::object& target, const std::string& model, const py::object& fix, int bins, int starts,
              int max_iterations, uint64_t seed, int threads) {
  FitOptions o;
  o.options = options_of(model, false);
  if (bins < 10) throw py::value_error(fmt::format("bins = {} must be at least 10", bins));
  if (starts < 1) throw py::value_error(fmt::format("starts = {} must be positive", starts));
  if (max_iterations < 1) throw py::value_error(fmt::format("max_iterations = {} must be positive", max_iterations));
  check_threads(threads);
  o.bins = bins, o.starts = starts, o.max_iterations = max_iterations, o.seed = seed, o.threads = threads;
  if (!fix.is_none()) {
    for (const auto& [k, v] : fix.cast<py::dict>()) {
      const std::string name = py::str(k);
      const auto p = param_from_name(name);
      if (!p) throw py::value_error(fmt::format("fix: '{}' is not a material parameter", name));
      const double x = v.cast<double>();
      if (!(x >= 0.0 && x <= 1.0)) throw py::value_error(fmt::format("fix: {} = {} is out of range [0, 1]", name, x));
      o.fixed.emplace_back(*p, float(x));
    }
  }
  FitResult r;
  if (py::isinstance<PyMeasured>(target) && target.cast<const PyMeasured&>().merl) {
    const PyMeasured& measured = target.cast<const PyMeasured&>();
    interruptible([&](const std::atomic<bool>& cancel) {
      o.cancel = &cancel;
      r = fit_measured(*measured.merl, o);
    });
  } else {
    const std::vector<FitBin> data = target_bins(target, bins, seed, false);
    interruptible([&](const std::atomic<bool>& cancel) {
      o.cancel = &cancel;
      r = fit_disney(data, o);
    });
  }
  MaterialSpec spec{"fit of " + target_name(target), r.material, o.options, nullptr, nullptr, nullptr, nullptr};
  return py::make_tuple(PyMaterial(spec), r.rms_log_error);
}

// `facet fit TARGET --brdf FILE`: the Brdf's float and colour parameters, from its current values.
py::tuple fit_brdf(const py::object& target, const PyBrdfFile& model, const std::vector<std::string>& fix, int bins, int starts,
                   uint64_t seed) {
  if (bins < 10) throw py::value_error(fmt::format("bins = {} must be at least 10", bins));
  if (starts < 1) throw py::value_error(fmt::format("starts = {} must be positive", starts));
  FileFitOptions o;
  o.bins = bins, o.starts = starts, o.seed = seed, o.fixed = fix;
  const std::vector<FitBin> data = target_bins(target, bins, seed, true);
  FileFitResult r;
  std::shared_ptr<const FileBrdf> fitted;
  interruptible([&](const std::atomic<bool>& cancel) {
    o.cancel = &cancel;
    GlslBrdf glsl(model.file->file());
    r = fit_brdf_file(glsl, data, o);
    FileBrdf::Params ps;
    for (const BrdfParam& q : r.params)
      ps.emplace_back(q.name, param_value_text(q));
    fitted = FileBrdf::load(model.file->file().path, ps);
  });
  return py::make_tuple(PyBrdfFile(std::move(fitted)), r.rms_log_error);
}

py::array_t<float> image_array(const Image& img) {
  py::array_t<float> out(std::vector<py::ssize_t>{img.height, img.width, 3});
  float* o = out.mutable_data();
  for (size_t i = 0; i < img.pixels.size(); ++i) o[3 * i] = img.pixels[i].r, o[3 * i + 1] = img.pixels[i].g, o[3 * i + 2] = img.pixels[i].b;
  return out;
}

// `facet render` as a call: the image (H, W, 3); with `aovs` also a dict of the layers; with
// `out` the files the CLI writes (the same run_render_job), the image returned as well.
py::object render_scene(const py::object& scene, const std::string& scene_text, const std::string& builtin,
                        std::optional<int> spp, std::optional<int> width, std::optional<int> height,
                        std::optional<int> max_depth, uint64_t seed, int threads, const std::string& model,
                        const std::string& env, std::optional<float> env_strength, std::optional<float> env_rotation,
                        std::optional<double> time, const std::vector<std::string>& aovs, const std::string& out_path,
                        float exposure, bool quiet, std::optional<float> aperture_radius, std::optional<float> focus_distance,
                        const std::string& shadow_caustics) {
  RenderJob job;
  if (!shadow_caustics.empty()) {
    job.shadow_caustics = shadow_caustics_from_name(shadow_caustics);
    if (!job.shadow_caustics) throw py::value_error(fmt::format("shadow_caustics = '{}' is not off, delta or all", shadow_caustics));
  }
  if (!scene.is_none()) job.scene_path = py::str(scene);
  job.scene_text = scene_text;
  job.builtin = builtin;
  job.write = !out_path.empty();
  job.out = job.write ? out_path : "facet-python.exr";  // not written without `out`: the image is returned
  job.spp = spp, job.width = width, job.height = height, job.max_depth = max_depth;
  job.env_rotation = env_rotation;
  job.aperture_radius = aperture_radius, job.focus_distance = focus_distance;
  job.aovs = aovs;
  job.exposure = exposure;
  if (time) {
    if (!(*time > 0) || !std::isfinite(*time)) throw py::value_error(fmt::format("time = {} is not a positive number of seconds", *time));
    job.settings.time_limit_s = *time;
    if (!spp) job.spp = 1 << 24;  // the budget decides, as `facet render --time`
  }
  if (job.write) check_writable_destination(job.out);
  job.settings.seed = seed;
  check_threads(threads);
  job.settings.threads = threads;
  if (!model.empty()) job.settings.model = options_of(model, false).model;
  job.env_path = env;
  job.env_strength = env_strength;
  // The job's checks name the CLI's options (--builtin, --spp): here they are Python arguments.
  const auto as_python = [](const InputError& e) {
    std::string m = e.what();
    if (m.rfind("--", 0) == 0) {
      size_t end = m.find_first_of(": =", 2);
      if (end == std::string::npos) end = m.size();
      std::string name = m.substr(2, end - 2);
      std::replace(name.begin(), name.end(), '-', '_');
      m = name + m.substr(end);
    }
    return InputError(m);
  };
  PreparedRender p = [&] {
    try {
      return prepare(job);
    } catch (const InputError& e) {
      throw as_python(e);
    }
  }();
  RenderJobResult r;
  // Ctrl-C (KeyboardInterrupt) stops the render at the end of the pass in progress (nothing written).
  interruptible([&](const std::atomic<bool>& cancel) {
    p.settings.cancel = &cancel;
    r = run_render_job(job, p);
  });
  if (job.write && !quiet) {
    std::string files;
    for (const std::string& w : r.written) files += (files.empty() ? "" : ", ") + w;
    py::print(fmt::format("facet.render: wrote {} ({} spp{}, {:.2f} s)", files, r.stats.spp,
                          r.stats.time_limited ? fmt::format(", stopped by time = {:g} s", *time) : "", r.stats.seconds),
              py::arg("file") = py::module_::import("sys").attr("stderr"));
  }
  py::array_t<float> image = image_array(r.image);
  if (aovs.empty()) return image;
  py::dict layers;
  const auto wants = [&](const char* name) { return std::find(aovs.begin(), aovs.end(), name) != aovs.end(); };
  if (wants("albedo")) layers["albedo"] = image_array(r.aovs.albedo);
  if (wants("normal")) layers["normal"] = image_array(r.aovs.normal);
  if (wants("depth")) {
    py::array_t<float> d(std::vector<py::ssize_t>{r.image.height, r.image.width});
    std::copy(r.aovs.depth.begin(), r.aovs.depth.end(), d.mutable_data());
    layers["depth"] = d;
  }
  return py::make_tuple(image, layers);
}

}  // namespace
}  // namespace facet

PYBIND11_MODULE(_facet, m) {
  using namespace facet;
  m.doc() = "facet: the microfacet BRDF toolkit's library (see help(facet) for the overview)";
  m.attr("__version__") = FACET_VERSION;

  static py::exception<InputError> input_error(m, "InputError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      input_error(e.what());
    }
  });

  py::class_<PyMaterial> material_class(m, "Material", R"doc(
A Disney principled material: the parameters of the CSV contract and of facet's JSON materials;
or, with model="openpbr", an OpenPBR Surface material by the specification's own names
(base_color, base_metalness, specular_roughness, coat_weight, fuzz_weight, ...; a colour as three
numbers or one grey value; docs/openpbr.md), e.g. Material(model="openpbr", base_metalness=1,
base_color=[0.94, 0.78, 0.37], specular_color=[0.99, 0.92, 0.7]).

Material(**params) takes the JSON form's keys as keyword arguments — baseColor (linear RGB, three
numbers or one grey value), metallic, subsurface, specular, roughness, specularTint, anisotropic,
sheen, sheenTint, clearcoat, clearcoatGloss (each in [0, 1]); specTrans, diffTrans in [0, 1],
ior in [1, 3], thin (transmission, model "principled"); model ("principled" or "disney2012"),
gRemap (the 2012 notes' G remap), name. Missing ones take the Disney defaults. A bad value raises
ValueError naming the key. The BRDF is built once, here, and shared by every call that uses it.
)doc");
  material_class.def(py::init([](const py::kwargs& kw) { return PyMaterial(parse_material_json(material_json(kw), "facet.Material")); }))
      .def_static("from_json", [](const py::object& j) {
        if (py::isinstance<py::str>(j)) {
          nlohmann::json parsed;
          try {
            parsed = nlohmann::json::parse(j.cast<std::string>());
          } catch (const nlohmann::json::exception& e) {
            throw InputError(fmt::format("facet.Material.from_json: {}", e.what()));
          }
          return PyMaterial(parse_material_json(parsed, "facet.Material.from_json"));
        }
        return PyMaterial(parse_material_json(material_json(j), "facet.Material.from_json"));
      }, py::arg("json"), "A material from its JSON form: a dict, or JSON text.")
      .def("replace", [](const PyMaterial& pm, const py::kwargs& kw) {
        nlohmann::json j = material_to_json(pm.spec);
        const nlohmann::json changes = material_json(kw);
        for (const auto& [k, v] : changes.items()) j[k] = v;
        return PyMaterial(parse_material_json(j, "facet.Material.replace"));
      }, "A copy with the given parameters changed: m.replace(roughness=0.2).")
      .def(py::pickle([](const PyMaterial& pm) { return material_to_json(pm.spec).dump(); },
                      [](const std::string& text) { return PyMaterial(parse_material_json(nlohmann::json::parse(text), "pickle")); }))
      .def_static("load", [](const std::string& path) { return PyMaterial(load_material_file(path)); }, py::arg("path"),
                  "Reads a JSON material file (the form `facet fit` prints).")
      .def("to_json", [](const PyMaterial& pm) { return from_json(material_to_json(pm.spec)); },
           "The JSON form as a dict: Material(**m.to_json()) is the same material.")
      .def_property_readonly("name", [](const PyMaterial& pm) { return pm.spec.name; })
      .def_property_readonly("model", [](const PyMaterial& pm) { return pm.spec.openpbr ? std::string("openpbr") : std::string(model_name(pm.spec.options.model)); })
      .def_property_readonly("gRemap", [](const PyMaterial& pm) { return pm.spec.options.g_remap; })
      .def_property_readonly("baseColor", [](const PyMaterial& pm) {
        const Rgb c = pm.spec.material.base_color;
        return py::make_tuple(shortest(c.r), shortest(c.g), shortest(c.b));
      }, "Linear RGB.")
      .def_property_readonly("specTrans", [](const PyMaterial& pm) { return shortest(pm.spec.material.spec_trans); })
      .def_property_readonly("diffTrans", [](const PyMaterial& pm) { return shortest(pm.spec.material.diff_trans); })
      .def_property_readonly("ior", [](const PyMaterial& pm) { return shortest(pm.spec.material.ior); })
      .def_property_readonly("thin", [](const PyMaterial& pm) { return pm.spec.material.thin; })
      .def_property_readonly("transmissive", [](const PyMaterial& pm) { return pm.brdf->transmissive() != nullptr; },
                             "Whether the material transmits (its BSDF covers the sphere).")
      .def_property_readonly("energy_conserving", [](const PyMaterial& pm) { return pm.brdf->energy_conserving(); },
                             "Whether the model promises albedo <= 1 (principled does, disney2012 does not).")
      .def("__repr__", [](const PyMaterial& pm) { return "facet.Material(**" + material_to_json(pm.spec).dump() + ")"; });

  for (MaterialParam p : all_params()) {
    if (p == MaterialParam::base_color_r || p == MaterialParam::base_color_g || p == MaterialParam::base_color_b) continue;
    material_class.def_property_readonly(std::string(param_name(p)).c_str(), [p](const PyMaterial& pm) { return shortest(get_param(pm.spec.material, p)); });
  }

  py::class_<PyMeasured>(m, "Measured", R"doc(
A measured BRDF: MERL's format (90 x 90 x 180 bins, three float64 channels), or an RGL tensor
file (`.bsdf`, Dupuy & Jakob 2018: the paper's parameterisation, its own importance sampler).

Measured.load(path, trilinear=False) reads and validates a file (by its extension); Measured.tabulate(material)
samples an analytic material at the bins' centres; save(path) writes the file atomically. A
Measured is accepted wherever a Material is (eval, sample, pdf, albedo, verify, fit).
)doc")
      .def_static("load", [](const std::string& path, bool trilinear) {
        if (is_rgl_path(path)) {
          if (trilinear) throw py::value_error("trilinear applies to a MERL .binary file, not an RGL .bsdf file");
          return PyMeasured(std::make_shared<const RglBrdf>(RglBrdf::load(path)), path);
        }
        auto merl = std::make_shared<MerlBrdf>(MerlBrdf::load(path));
        if (trilinear) {
          py::gil_scoped_release release;
          merl->set_lookup(MerlLookup::trilinear);
          merl->build_sampler();
        }
        return PyMeasured(std::move(merl), path);
      }, py::arg("path"), py::arg("trilinear") = false)
      .def_static("tabulate", [](const PyMaterial& material) {
        if (material.brdf->transmissive()) throw py::value_error("tabulate: a transmissive material has no MERL form (the format is a BRDF)");
        std::shared_ptr<const AnyBrdf> b = material.brdf;
        std::shared_ptr<MerlBrdf> merl;
        {
          py::gil_scoped_release release;
          merl = std::make_shared<MerlBrdf>(MerlBrdf::tabulate([&](Vec3 wo, Vec3 wi) { return b->eval(wo, wi); }));
        }
        return PyMeasured(std::move(merl), material.spec.name.empty() ? "tabulated" : material.spec.name);
      }, py::arg("material"), "The MERL table of an analytic material (as `facet brdf tabulate`).")
      .def("save", [](const PyMeasured& pm, const std::string& path) {
        if (!pm.merl) throw py::value_error("save writes MERL tables; this Measured is an RGL .bsdf file");
        pm.merl->save(path);
      }, py::arg("path"))
      .def_property_readonly("name", [](const PyMeasured& pm) { return pm.name; })
      .def_property_readonly("invalid_samples", [](const PyMeasured& pm) { return pm.merl ? pm.merl->invalid_samples() : size_t(0); },
                             "Bins marked as not measured (negative values).")
      .def("__repr__", [](const PyMeasured& pm) { return "facet.Measured('" + pm.name + "')"; });

  py::class_<PyBrdfFile>(m, "Brdf", R"doc(
A BRDF Explorer .brdf file: a parameter table and a GLSL function, evaluated by a real GLSL
implementation (desktop OpenGL 4.3 compute on Mesa's llvmpipe where there is no GPU).

Brdf.load(path, **params) reads, sets parameters (numbers, booleans, (r, g, b) colours), compiles
and tabulates it. A Brdf is accepted wherever a Material is: eval returns the GLSL's own values,
albedo estimates the GLSL's albedo, sample and pdf use facet's tabulated sampler for it (the
sample's weight from the GLSL's f).
)doc")
      .def_static("load", [](const std::string& path, const py::kwargs& params) {
        FileBrdf::Params ps;
        for (const auto& [k, v] : params) {
          const std::string name = py::str(k);
          // Each value as --param NAME=VALUE text, built by fmt (GCC 12 warns, falsely, on string
          // operator= and operator+ here: -Wrestrict).
          std::string value;
          if (py::isinstance<py::bool_>(v)) {
            value = fmt::format("{}", v.cast<bool>() ? 1 : 0);
          } else if (py::isinstance<py::sequence>(v) && !py::isinstance<py::str>(v)) {
            std::vector<double> xs;
            for (const auto& x : v.cast<py::sequence>()) xs.push_back(x.cast<double>());
            value = fmt::format("{}", fmt::join(xs, ","));
          } else {
            value = fmt::format("{}", v.cast<double>());
          }
          ps.emplace_back(name, value);
        }
        std::shared_ptr<const FileBrdf> f;
        {
          py::gil_scoped_release release;
          f = FileBrdf::load(path, ps);
        }
        return PyBrdfFile(std::move(f));
      }, py::arg("path"))
      .def_property_readonly("name", [](const PyBrdfFile& b) { return b.file->file().name; })
      .def_property_readonly("params", [](const PyBrdfFile& b) {
        py::dict d;
        for (const BrdfParam& p : b.file->file().params) {
          if (p.type == BrdfParam::Type::color) d[py::str(p.name)] = py::make_tuple(p.value.r, p.value.g, p.value.b);
          else if (p.type == BrdfParam::Type::boolean) d[py::str(p.name)] = p.value.r != 0;
          else d[py::str(p.name)] = p.value.r;
        }
        return d;
      }, "The parameters' values, in the file's order.")
      .def_property_readonly("isotropic", [](const PyBrdfFile& b) { return b.file->isotropic(); })
      .def("__repr__", [](const PyBrdfFile& b) {
        return fmt::format("facet.Brdf.load('{}', {})", b.file->file().path, describe_params(b.file->file()));
      });

  const auto kw = [] { return py::kw_only(); };
  m.def("eval", &eval, py::arg("material"), py::arg("wo"), py::arg("wi"), kw(), py::arg("model") = "principled",
        py::arg("g_remap") = false, py::arg("threads") = 0, R"doc(
f(wo, wi) per row: float32 array (N, 3), linear RGB, 1/sr.

material: a Material or Measured (broadcast to every row), a sequence of N of them, or a structured
array of N rows of material parameters (facet.material_array; `model` and `g_remap` apply to it).
wo, wi: (N, 3) or (3,) directions in the local frame (normal +z, tangent +x), float32 or float64,
any strides, unit length to 1e-3 (renormalised, as the CSV contract). Rows broadcast: each
argument has N rows or 1. threads: 0 uses every core; the result does not depend on it.
)doc");
  m.def("pdf", &pdf, py::arg("material"), py::arg("wo"), py::arg("wi"), kw(), py::arg("model") = "principled",
        py::arg("g_remap") = false, py::arg("threads") = 0,
        "The density (per solid angle) of sample() at wi: float32 array (N,). Arguments as for eval.");
  m.def("sample", &sample, py::arg("material"), py::arg("wo"), py::arg("u"), kw(), py::arg("model") = "principled",
        py::arg("g_remap") = false, py::arg("threads") = 0, R"doc(
Samples wi for each (wo, u): returns (wi (N, 3), pdf (N,), weight (N, 3)), weight = f |cos θi| / pdf.

u: (N, 3) or (3,) uniform numbers in [0, 1): u[:, :2] pick the direction within a lobe, u[:, 2]
the lobe. A failed sample has pdf 0 and wi, weight 0. Other arguments as for eval.
)doc");
  m.def("albedo", &albedo, py::arg("material"), py::arg("cos_theta_o"), py::arg("n") = 100000, kw(), py::arg("seed") = 1,
        py::arg("model") = "principled", py::arg("g_remap") = false, py::arg("threads") = 0, R"doc(
Directional albedo E(wo) = ∫ f |cos θi| dωi per row (of flux, over the sphere, for a transmissive
material), by n importance samples: returns (albedo (N, 3), std_error (N, 3)).

cos_theta_o: a number or a 1-D array of cos θo (wo = (sin θo, 0, cos θo)), or (N, 3) directions.
Row i uses the random stream albedo_row_seed(seed, i) — the rows of `facet brdf albedo`.
)doc");

  m.def("verify", &verify, kw(), py::arg("model") = "principled", py::arg("g_remap") = false, py::arg("samples") = 100000,
        py::arg("pairs") = 10000, py::arg("random_materials") = 200, py::arg("seed") = 1, py::arg("furnace_samples") = 400000,
        py::arg("measured") = py::none(), py::arg("threads") = 0, py::arg("only") = std::vector<std::string>{}, R"doc(
`facet verify` as data: positivity, reciprocity, albedo, chi-square and pdf normalisation over the
material sweep (or one Measured), and the white furnace table. only: the sweep's rows and furnace
rows whose names start with one of these prefixes (`facet verify --only`).

Returns a dict: passed, model, gains, losses, chi2_tests, chi2_threshold; materials, a list of one
dict per material (name, material, passed, negative, reciprocity, albedo_max, albedo_min, ...,
chi2_min_p, norm_error); furnace, one dict per row (name, phi_deg, cos_theta_o, albedo, std_error,
passed).
)doc");
  m.def("fit_brdf", &fit_brdf, py::arg("target"), py::arg("brdf"), kw(), py::arg("fix") = std::vector<std::string>{},
        py::arg("bins") = 1500, py::arg("starts") = 12, py::arg("seed") = 1, R"doc(
`facet fit TARGET --brdf FILE`: a Brdf's float and colour parameters (bools held, and the names in
fix) that best reproduce the target — a Measured, a Material or another Brdf — from the Brdf's
current values (Ceres, one GLSL batch per residual evaluation, docs/brdf-files.md). Returns
(Brdf with the fitted parameters, rms_log_error).
)doc");
  m.def("fit", &fit, py::arg("measured"), kw(), py::arg("model") = "principled", py::arg("fix") = py::none(),
        py::arg("bins") = 1500, py::arg("starts") = 24, py::arg("max_iterations") = 100, py::arg("seed") = 1,
        py::arg("threads") = 0, R"doc(
`facet fit`: the Disney parameters that best reproduce a Measured, or a Material's or a Brdf's
values at the MERL bins' centres (Ceres, docs/measured.md).
fix: {"parameter": value} held fixed. Returns (Material, rms_log_error).
)doc");
  m.def("_render", &render_scene, py::arg("scene"), py::arg("scene_text"), py::arg("builtin"), py::arg("spp"), py::arg("width"),
        py::arg("height"), py::arg("max_depth"), py::arg("seed"), py::arg("threads"), py::arg("model"), py::arg("env"),
        py::arg("env_strength"), py::arg("env_rotation"), py::arg("time"), py::arg("aovs"), py::arg("out"), py::arg("exposure"),
        py::arg("quiet"), py::arg("aperture_radius"), py::arg("focus_distance"), py::arg("shadow_caustics"));

  // The seed's terms, vectorised over numpy arrays (broadcasting): each a scalar function of
  // angles' cosines, built from the library's own functions.
  m.def("D_gtr", py::vectorize([](float cos_theta_h, float alpha, float gamma) { return D_gtr(dir_cos(cos_theta_h), alpha, gamma); }),
        py::arg("cos_theta_h"), py::arg("alpha"), py::arg("gamma"),
        "Seed eq. (3): the GTR distribution D(θh) = c / (1 + (α² − 1) cos²θh)^γ with its normalisation c (gtr_normalization).");
  m.def("gtr_normalization", py::vectorize([](double alpha, double gamma) { return gtr_normalization(alpha, gamma); }),
        py::arg("alpha"), py::arg("gamma"), "The constant c that makes ∫ D cos θh dω = 1 (docs/brdf.md derives it).");
  m.def("lambda_ggx", py::vectorize([](float cos_theta, float alpha) { return lambda_ggx(dir_cos(cos_theta), alpha, alpha); }),
        py::arg("cos_theta"), py::arg("alpha"), "Smith's Λ for GGX (isotropic).");
  m.def("G1", py::vectorize([](float cos_theta, float alpha) { return G1_ggx(dir_cos(cos_theta), alpha, alpha); }),
        py::arg("cos_theta"), py::arg("alpha"), "Seed eq. (5): Smith GGX masking G1 = 1 / (1 + Λ).");
  m.def("_G2_separable", py::vectorize([](float co, float ci, float alpha) { return G2_separable(dir_cos(co), dir_cos(ci), alpha, alpha); }));
  m.def("_G2_correlated", py::vectorize([](float co, float ci, float alpha) { return G2_correlated(dir_cos(co), dir_cos(ci), alpha, alpha); }));
  m.def("F_schlick", py::vectorize([](float f0, float cos_theta_d) { return F_schlick(f0, cos_theta_d); }), py::arg("f0"),
        py::arg("cos_theta_d"), "Seed eq. (4): Schlick's Fresnel F0 + (1 − F0)(1 − cos θd)⁵.");
  m.def("F_dielectric", py::vectorize([](float cos_theta_i, float eta) { return F_dielectric(cos_theta_i, eta); }),
        py::arg("cos_theta_i"), py::arg("eta"), "The exact unpolarised Fresnel reflectance of a dielectric (1 at total internal reflection).");
  m.def("Fd_burley", py::vectorize([](float ci, float co, float cd, float r) { return Fd_burley(ci, co, cd, r); }),
        py::arg("cos_theta_i"), py::arg("cos_theta_o"), py::arg("cos_theta_d"), py::arg("roughness"),
        "Seed eqs. (8)–(9): the Burley diffuse with retro-reflection, (1/π)·burley_retro_factor; f_d = baseColor·Fd_burley.");
  m.def("burley_retro_factor", py::vectorize([](float ci, float co, float cd, float r) { return burley_retro_factor(ci, co, cd, r); }),
        py::arg("cos_theta_i"), py::arg("cos_theta_o"), py::arg("cos_theta_d"), py::arg("roughness"),
        "(1 + (FD90 − 1)(1 − cos θi)⁵)(1 + (FD90 − 1)(1 − cos θo)⁵), FD90 = 0.5 + 2·roughness·cos²θd: Burley's factor.");
  m.def("alpha_from_roughness", py::vectorize([](float r) { return alpha_from_roughness(r); }), py::arg("roughness"),
        "α = roughness² (clamped to 0.001).");
  m.def("alpha_g_remap", py::vectorize([](float r) { return alpha_g_remap(r); }), py::arg("roughness"),
        "Seed eq. (7): the 2012 G remap αg = (0.5 + roughness/2)².");
  m.def("clearcoat_alpha", py::vectorize([](float g) { return clearcoat_alpha(g); }), py::arg("clearcoat_gloss"),
        "GTR1's α for the clearcoat: mix(0.1, 0.001, clearcoatGloss).");
  m.def("f0_from_ior", py::vectorize([](float eta) { return f0_from_ior(eta); }), py::arg("ior"));
  m.def("ior_from_f0", py::vectorize([](float f0) { return ior_from_f0(f0); }), py::arg("f0"));
  m.def("f0_from_specular", py::vectorize([](float s) { return f0_from_specular(s); }), py::arg("specular"));
  m.def("specular_from_ior", py::vectorize([](float eta) { return specular_from_ior(eta); }), py::arg("ior"));
  m.def("_defaults", [] {
    py::dict d;
    const DisneyMaterial defaults;
    for (MaterialParam p : all_params()) d[py::str(std::string(param_name(p)))] = shortest(get_param(defaults, p));
    return d;
  });
  m.def("albedo_row_seed", &albedo_row_seed, py::arg("seed"), py::arg("row"));
}
