#include "core/database/database_build.hpp"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <thread>

#include "core/assets/manifest.hpp"
#include "core/common/rng.hpp"
#include "core/database/db_writer.hpp"
#include "core/database/sha256.hpp"

namespace haptoscope::database {
namespace {

namespace fs = std::filesystem;
constexpr std::uint64_t kPurposeObject = 0x4f424a4543543031ull;  // "OBJECT01"

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

bool is_mesh_file(const fs::path& p) {
  std::string ext = p.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".obj" || ext == ".stl" || ext == ".ply" || ext == ".off" || ext == ".gltf" || ext == ".glb";
}

// Leftover OUT.tmp-<pid> files of builds that died (their process no longer exists).
void remove_stale_temporaries(const std::string& out_path) {
  const fs::path out(out_path);
  const fs::path dir = out.has_parent_path() ? out.parent_path() : fs::path(".");
  const std::string prefix = out.filename().string() + ".tmp-";
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string n = e.path().filename().string();
    if (n.rfind(prefix, 0) != 0) continue;
    const std::string pid_text = n.substr(prefix.size());
    if (pid_text.empty() || pid_text.find_first_not_of("0123456789") != std::string::npos) continue;
    const long pid = std::strtol(pid_text.c_str(), nullptr, 10);
    if (pid <= 0 || pid == static_cast<long>(::getpid())) continue;
    if (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) fs::remove(e.path(), ec);
  }
}

Status sync_directory_of(const std::string& path) {
  const fs::path p(path);
  const std::string dir = p.has_parent_path() ? p.parent_path().string() : ".";
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return make_error(dir, "", "cannot open the directory to sync it");
  ::fsync(fd);
  ::close(fd);
  return ok_status();
}

// One object that needs building, shared between the workers and the writing thread.
struct Slot {
  std::size_t input = 0;
  std::string input_hash;
  bool done = false;
  std::optional<ObjectModel> model;
  std::string error;
  double seconds = 0.0;
};

Result<ObjectModel> build_one(const BuildInput& in, const DatabaseParams& params, const std::string& hash,
                              const std::function<void(const char*)>& stage) {
  const auto t0 = std::chrono::steady_clock::now();
  stage("load");
  sim::MeshLoadOptions options;
  if (!sim::parse_units(in.units, options.units))
    return make_error(in.mesh_path, "units", "expected m, cm or mm, got \"" + in.units + "\"");
  options.fit_max_length = in.fit_max_length;
  auto loaded = sim::load_mesh(in.mesh_path, options);
  if (!loaded) return loaded.error();
  if (loaded->mesh.triangles.size() > params.max_triangles)
    return make_error(in.mesh_path, "",
                      std::to_string(loaded->mesh.triangles.size()) +
                          " triangles, more than the database limit of " +
                          std::to_string(params.max_triangles) + "; decimate the mesh");
  const double load_seconds = seconds_since(t0);
  const std::uint64_t seed =
      derive_seed(params.seed, kPurposeObject, std::stoull(hash.substr(0, 16), nullptr, 16));
  ObjectModel m = build_object_model(loaded->mesh, params, seed, stage);
  m.times.load = load_seconds;
  return m;
}

}  // namespace

const char* to_string(ObjectStatus status) {
  switch (status) {
    case ObjectStatus::built:
      return "built";
    case ObjectStatus::unchanged:
      return "unchanged";
    case ObjectStatus::failed:
      return "FAILED";
  }
  return "?";
}

Result<std::vector<BuildInput>> inputs_from_manifest(const std::string& manifest_path) {
  auto manifest = assets::load_manifest(manifest_path);
  if (!manifest) return manifest.error();
  std::vector<BuildInput> out;
  for (const assets::AssetEntry& e : manifest->objects) {
    BuildInput in;
    in.name = e.name;
    in.mesh_path = e.file;
    // Relative to the assets folder's parent (the source tree), as sessions record it: files travel.
    std::error_code ec;
    const fs::path base = fs::path(manifest_path).parent_path().parent_path();
    const fs::path rel = fs::relative(e.file, base.empty() ? fs::path(".") : base, ec);
    in.stored_path = ec || rel.empty() ? e.file : rel.generic_string();
    in.source = e.source;
    in.licence = e.licence;
    in.units = e.units;
    in.fit_max_length = e.fit_max_length;
    in.tags = e.tags;
    out.push_back(std::move(in));
  }
  return out;
}

Result<std::vector<BuildInput>> inputs_from_paths(const std::vector<std::string>& paths,
                                                  const std::string& units, double fit_max_length) {
  std::vector<BuildInput> out;
  const auto add = [&](const fs::path& p) {
    BuildInput in;
    in.name = p.stem().string();
    in.mesh_path = p.string();
    in.source = "mesh file " + p.filename().string();
    in.licence = "unknown";
    in.units = units;
    in.fit_max_length = fit_max_length;
    out.push_back(std::move(in));
  };
  for (const std::string& s : paths) {
    std::error_code ec;
    const fs::path p(s);
    if (fs::is_directory(p, ec)) {
      std::vector<fs::path> files;
      for (const auto& e : fs::directory_iterator(p, ec))
        if (e.is_regular_file(ec) && is_mesh_file(e.path())) files.push_back(e.path());
      std::sort(files.begin(), files.end());
      if (files.empty())
        return make_error(s, "", "directory contains no mesh files (.obj .stl .ply .off .gltf .glb)");
      for (const auto& f : files) add(f);
    } else {
      add(p);  // a missing or unreadable file fails as that object, not the whole build
    }
  }
  return out;
}

Result<std::string> input_hash(const BuildInput& input, const DatabaseParams& params) {
  std::ifstream f(input.mesh_path, std::ios::binary);
  if (!f) return make_error(input.mesh_path, "", "cannot open the mesh file");
  Sha256 h;
  h.update("haptoscope-input/1");
  h.update_u64(static_cast<std::uint64_t>(detail::kFormatVersion));
  std::vector<char> buf(1 << 16);
  std::uint64_t bytes = 0;
  while (f) {
    f.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    const auto n = static_cast<std::size_t>(f.gcount());
    h.update(std::string_view(buf.data(), n));
    bytes += n;
  }
  if (f.bad()) return make_error(input.mesh_path, "", "read error");
  h.update_u64(bytes);
  h.update(input.units);
  h.update_f64(input.fit_max_length);
  h.update(params_hash(params));
  return h.hex();
}

Result<BuildSummary> build_database(const std::vector<BuildInput>& inputs, const DatabaseParams& params,
                                    const std::string& out_path, const BuildOptions& options) {
  const auto t_start = std::chrono::steady_clock::now();
  BuildSummary summary;
  summary.path = out_path;
  {
    std::map<std::string, std::string> seen;
    for (const auto& in : inputs) {
      if (in.name.empty() || in.name.size() > 256)
        return make_error(in.mesh_path, "name", "object names must have 1..256 characters");
      auto [it, fresh] = seen.emplace(in.name, in.mesh_path);
      if (!fresh)
        return make_error(
            in.mesh_path, "",
            "object name \"" + in.name + "\" is also used by " + it->second + "; names must be unique");
    }
  }
  const int jobs = std::clamp(options.jobs, 1, 64);

  // The existing database: reused for unchanged objects; anything else at OUT is never overwritten.
  std::optional<DatabaseInfo> old_info;
  detail::DbHandle old_db;
  std::error_code ec;
  // A database of an older format is replaced (every object is rebuilt: the input hash includes the
  // format version); anything else at OUT that cannot be read is never overwritten.
  if (fs::exists(out_path, ec) && !detail::is_older_format(out_path)) {
    auto info = read_database_info(out_path);
    auto db = detail::open_untrusted(out_path);
    if (!info || !db)
      return make_error(out_path, "",
                        "exists but is not a readable Haptoscope database (" +
                            (info ? db.error().message : info.error().message) +
                            "); remove it or choose another --out");
    old_info = std::move(*info);
    old_db = std::move(*db);
  }
  remove_stale_temporaries(out_path);
  const std::string tmp_path = out_path + ".tmp-" + std::to_string(::getpid());
  auto writer = detail::DbWriter::create(tmp_path, params);
  if (!writer) return writer.error();

  std::map<std::string, const ObjectInfo*> old_by_name;
  if (old_info)
    for (const auto& o : old_info->objects) old_by_name[o.name] = &o;

  std::mutex mutex;  // guards slots, progress calls
  std::condition_variable ready;
  const auto progress = [&](std::size_t i, const std::string& stage, const ObjectReport* report) {
    if (!options.progress) return;
    BuildProgress p;
    p.object = i;
    p.name = inputs[i].name;
    p.stage = stage;
    p.report = report;
    options.progress(p);
  };
  const auto locked_progress = [&](std::size_t i, const std::string& stage) {
    std::lock_guard<std::mutex> lock(mutex);
    progress(i, stage, nullptr);
  };

  summary.objects.resize(inputs.size());
  std::vector<Slot> slots;
  std::vector<int> slot_of(inputs.size(), -1);
  std::vector<std::string> hashes(inputs.size());
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    ObjectReport& r = summary.objects[i];
    r.name = inputs[i].name;
    r.mesh_path = inputs[i].mesh_path;
    progress(i, "hash", nullptr);
    auto h = input_hash(inputs[i], params);
    if (!h) {
      r.status = ObjectStatus::failed;
      r.error = h.error().message;
      continue;
    }
    hashes[i] = *h;
    const auto it = old_by_name.find(inputs[i].name);
    if (it != old_by_name.end() && it->second->input_hash == *h) {
      r.status = ObjectStatus::unchanged;
      continue;
    }
    slot_of[i] = static_cast<int>(slots.size());
    slots.push_back(Slot{i, *h, false, std::nullopt, {}, 0.0});
  }

  std::atomic<std::size_t> next{0};
  std::atomic<bool> cancel{false};
  const auto worker = [&] {
    for (;;) {
      const std::size_t k = next.fetch_add(1);
      if (k >= slots.size() || cancel.load()) return;
      Slot& slot = slots[k];
      const auto t0 = std::chrono::steady_clock::now();
      Result<ObjectModel> model = Error{};
      try {
        model = build_one(inputs[slot.input], params, slot.input_hash,
                          [&](const char* stage) { locked_progress(slot.input, stage); });
      } catch (const std::exception& e) {  // e.g. out of memory inside a third-party library
        model = make_error(inputs[slot.input].mesh_path, "", std::string("build failed: ") + e.what());
      }
      std::lock_guard<std::mutex> lock(mutex);
      slot.seconds = seconds_since(t0);
      if (model) {
        slot.model = std::move(*model);
      } else {
        slot.error = model.error().message;
      }
      slot.done = true;
      ready.notify_all();
    }
  };
  std::vector<std::thread> threads;
  for (int t = 0; t < std::min<int>(jobs, static_cast<int>(slots.size())); ++t) threads.emplace_back(worker);
  const auto stop_workers = [&] {
    cancel = true;
    for (auto& t : threads) t.join();
    threads.clear();
  };

  // Write in input order as the objects complete (bounded memory: finished models are freed).
  std::vector<ObjectInfo> written;
  std::size_t rows = 0;
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    ObjectReport& r = summary.objects[i];
    ObjectInfo info;
    info.name = inputs[i].name;
    info.source = inputs[i].source;
    info.licence = inputs[i].licence;
    info.mesh_path = inputs[i].stored_path.empty() ? inputs[i].mesh_path : inputs[i].stored_path;
    info.units = inputs[i].units;
    info.fit_max_length = inputs[i].fit_max_length;
    info.tags = inputs[i].tags;
    info.input_hash = hashes[i];
    if (r.status == ObjectStatus::unchanged) {
      const ObjectInfo& old = *old_by_name.at(info.name);
      if (Status s = writer->copy(old_db.get(), out_path, info); !s) {
        stop_workers();
        fs::remove(tmp_path, ec);
        return s.error();
      }
      info.model_hash = old.model_hash;
      r.fine = old.fine_count;
      r.coarse = old.coarse_count;
      r.features = old.feature_count;
      r.coverage = old.coverage;
      r.reachable = old.reachable;
      r.coverage_of_reachable = old.coverage_of_reachable;
      r.scan_iterations = old.scan_iterations;
      r.times = old.times;
      written.push_back(info);
      if (options.after_write) options.after_write(++rows);
      std::lock_guard<std::mutex> lock(mutex);
      progress(i, "done", &r);
      continue;
    }
    if (slot_of[i] < 0) {  // failed before building (unreadable file)
      std::lock_guard<std::mutex> lock(mutex);
      progress(i, "done", &r);
      continue;
    }
    Slot& slot = slots[static_cast<std::size_t>(slot_of[i])];
    {
      std::unique_lock<std::mutex> lock(mutex);
      ready.wait(lock, [&] { return slot.done; });
    }
    r.seconds = slot.seconds;
    if (!slot.model) {
      r.status = ObjectStatus::failed;
      r.error = slot.error;
      std::lock_guard<std::mutex> lock(mutex);
      progress(i, "done", &r);
      continue;
    }
    locked_progress(i, "write");
    const auto t_write = std::chrono::steady_clock::now();
    ObjectModel& m = *slot.model;
    info.model_hash = model_hash(m);
    m.times.write = 0.0;
    if (Status s = writer->add(info, m); !s) {
      stop_workers();
      fs::remove(tmp_path, ec);
      return s.error();
    }
    m.times.write = seconds_since(t_write);
    r.status = ObjectStatus::built;
    r.fine = m.fine_points.size();
    r.coarse = m.coarse_points.size();
    r.features = m.features.size();
    r.coverage = m.coverage;
    r.reachable = m.reachable;
    r.coverage_of_reachable = m.coverage_of_reachable;
    r.scan_iterations = m.scan_iterations;
    r.times = m.times;
    r.seconds += m.times.write;
    summary.times += m.times;
    written.push_back(info);
    slot.model.reset();
    if (options.after_write) options.after_write(++rows);
    std::lock_guard<std::mutex> lock(mutex);
    progress(i, "done", &r);
  }
  stop_workers();

  summary.content_hash = content_hash(written);
  if (Status s = writer->finish(summary.content_hash); !s) {
    fs::remove(tmp_path, ec);
    return s.error();
  }
  old_db.reset();
  fs::rename(tmp_path, out_path, ec);
  if (ec) {
    fs::remove(tmp_path, ec);
    return make_error(out_path, "", "cannot rename the finished database into place: " + ec.message());
  }
  (void)sync_directory_of(out_path);
  if (old_info) {
    std::set<std::string> names;
    for (const auto& in : inputs) names.insert(in.name);
    for (const auto& o : old_info->objects) summary.dropped += names.count(o.name) == 0 ? 1 : 0;
  }
  for (const auto& r : summary.objects) {
    summary.built += r.status == ObjectStatus::built ? 1 : 0;
    summary.unchanged += r.status == ObjectStatus::unchanged ? 1 : 0;
    summary.failed += r.status == ObjectStatus::failed ? 1 : 0;
  }
  summary.seconds = seconds_since(t_start);
  return summary;
}

}  // namespace haptoscope::database
