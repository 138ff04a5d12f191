// The result files (sim/output.cpp, docs/result-files.md): a small run
// written and read back with the HDF5 C API (datasets, shapes, types,
// values, attributes), receivers.csv (header, digits), result.xmf (well
// formed, every HDF reference an existing dataset of the stated shape, one
// grid per snapshot, the broken bonds); a run that stops part way
// (destructor without finish(): .part names; SIGKILL in
// test_output_kill.cpp); the result folder's lock and refusals; I/O errors
// (message names the file, HDF5 prints nothing); the files opened by h5py
// and ParaView and plotted by scripts/plot_receivers.py when
// /usr/bin/python3 has them.
#include <catch2/catch.hpp>

#include "output_checks.hpp"

// ------------------------------------------------------------------ tests

TEST_CASE("result files of a small run read back", "[output]") {
  const fs::path dir = fresh_dir("complete") / "nested";  // parents created
  const run_data rd;
  const std::size_t n_samples = 7, n_snapshots = 3;
  {
    result_writer w(dir, test_info(), test_receivers(), rd.id, rd.x0, rd.y0, rd.material);
    CHECK(w.directory() == dir);
    for (std::size_t k = 0; k < n_samples; ++k) {
      add_sample_k(w, k, 3);
      if (k % 3 == 0) add_snapshot_k(w, k / 3);
    }
    run_stats s;
    s.steps = 560;
    s.simulated_time = 0.07;
    s.wall_seconds = 1.5;
    s.particle_steps_per_second = 1.12e5;
    s.completed = true;
    w.finish(s);
    CHECK_THROWS_AS(add_sample_k(w, n_samples, 3), std::logic_error);
    CHECK_THROWS_AS(w.finish(s), std::logic_error);
  }
  CHECK(!fs::exists(dir / "result.xmf.tmp"));
  // a completed run: the final names only, the lock file gone with the writer
  for (const char* part : {"result.h5.part", "receivers.csv.part", "result.xmf.part", ".mpsquake.lock"})
    CHECK(!fs::exists(dir / part));

  h5_file f(dir / "result.h5");
  REQUIRE(f.id >= 0);
  const hid_t root = f.id;

  SECTION("run attributes") {
    CHECK(attr_string(root, "scene_name") == "unit-output");
    CHECK(attr_string(root, "scene_path") == "cases/unit-output.toml");
    CHECK(attr_string(root, "scene_text") == test_info().scene_text);  // 100 kB: no 64 kB limit
    CHECK(attr_string(root, "overrides") == test_info().overrides);
    CHECK(attr_string(root, "revision") == "v0.1.0-test");
    CHECK(attr_string(root, "precision") == "double");
    CHECK(attr_string(root, "kernels") == "avx2");
    CHECK(attr_double(root, "threads") == 2);
    CHECK(attr_double(root, "D") == 1.0);
    CHECK(attr_double(root, "dt") == 1.25e-4);
    CHECK(attr_double(root, "dt_limit") == 1.4e-4);
    CHECK(attr_double(root, "particles") == double(n_particles));
    CHECK(attr_double(root, "steps") == 560);
    CHECK(attr_double(root, "simulated_time") == 0.07);
    CHECK(attr_double(root, "wall_seconds") == 1.5);
    CHECK(attr_double(root, "particle_steps_per_second") == 1.12e5);
    CHECK(attr_double(root, "completed") == 1);
    CHECK(attr_string(root, "format").rfind("mpsquake result 1", 0) == 0);
    CHECK(attr_string(root, "created").size() == 20);  // 2024-01-02T03:04:05Z
  }
  SECTION("receivers") {
    CHECK(read_strings(root, "/receivers/names") ==
          std::vector<std::string>{"slope-top", "mid-face", "toe"});
    CHECK(read_f8(root, "/receivers/x") == std::vector<double>{10.5, 15.0, 19.5});
    CHECK(read_f8(root, "/receivers/y") == std::vector<double>{14.0, 7.0, 0.5});
    CHECK(check_receivers(root, n_samples) == n_samples);
    CHECK(shape(root, "/receivers/acceleration")[0] == n_samples);
    const hid_t d = H5Dopen2(root, "/receivers/acceleration", H5P_DEFAULT);
    CHECK(attr_string(d, "units") == "m/s2");
    H5Dclose(d);
  }
  SECTION("particles and snapshots") {
    check_particles(root, rd);
    CHECK(attr_double(root, "/snapshots", "count") == double(n_snapshots));
    hsize_t links = 0;
    const hid_t g = H5Gopen2(root, "/snapshots", H5P_DEFAULT);
    H5Gget_num_objs(g, &links);
    H5Gclose(g);
    CHECK(links == n_snapshots);
    for (std::size_t k = 0; k < n_snapshots; ++k) check_snapshot(root, k, rd);
  }
  SECTION("receivers.csv") { CHECK(check_csv(dir) == n_samples); }
  SECTION("result.xmf") {
    CHECK(check_xmf(dir, root) == std::vector<double>{0.0, 0.05, 0.1});
  }
  SECTION("h5py reads it (optional)") {
    if (!have_python_module("h5py")) {
      WARN("no h5py in /usr/bin/python3: skipped");
      return;
    }
    const std::string cmd = "/usr/bin/python3 " + (source_dir / "output" / "check_h5py.py").string() +
                            " " + dir.string() + " 7 3 300";
    CHECK(std::system(cmd.c_str()) == 0);
  }
  SECTION("ParaView opens result.xmf (optional)") {
    if (!have_python_module("paraview.simple")) {
      WARN("no paraview in /usr/bin/python3: skipped");
      return;
    }
    const std::string cmd = "/usr/bin/python3 " + (source_dir / "output" / "check_paraview.py").string() +
                            " " + (dir / "result.xmf").string() + " 3 300";
    CHECK(std::system(cmd.c_str()) == 0);
  }
  SECTION("plot_receivers.py draws it (optional)") {
    if (!have_python_module("matplotlib")) {
      WARN("no matplotlib in /usr/bin/python3: skipped");
      return;
    }
    // a reference of the same layout, with comment lines and one receiver fewer
    {
      std::ofstream ref(dir / "ref.csv");
      ref << "# a reference\n# t in s\nt,toe_ax,toe_ay,slope-top_ax,slope-top_ay\n";
      for (int k = 0; k < 13; ++k) ref << 0.005 * k << ",0.1,0.2,0.3," << 0.01 * k << "\n";
    }
    const fs::path script = source_dir.parent_path().parent_path() / "scripts" / "plot_receivers.py";
    const std::string cmd = script.string() + " " + dir.string() + " --ref " +
                            (dir / "ref.csv").string() + " --ref-label FEM --out " +
                            (dir / "plot.png").string() + " >/dev/null 2>&1";
    REQUIRE(std::system(cmd.c_str()) == 0);
    CHECK(slurp(dir / "plot.png").substr(0, 8) == "\x89PNG\r\n\x1a\n");
  }
}

TEST_CASE("a writer destroyed without finish() leaves an interrupted run", "[output]") {
  const fs::path dir = fresh_dir("interrupted");
  const run_data rd;
  {
    result_writer w(dir, test_info(), test_receivers(), rd.id, rd.x0, rd.y0, rd.material);
    for (std::size_t k = 0; k < 4; ++k) add_sample_k(w, k, 3);
    add_snapshot_k(w, 0);
    add_snapshot_k(w, 1);
    CHECK(fs::exists(dir / ".mpsquake.lock"));  // the directory is held while the writer lives
  }
  // not completed: the files keep their .part names, and none has the final one
  for (const char* final_name : {"result.h5", "receivers.csv", "result.xmf"})
    CHECK(!fs::exists(dir / final_name));
  h5_file f(dir / "result.h5.part");
  REQUIRE(f.id >= 0);
  CHECK(attr_double(f.id, "completed") == 0);
  CHECK(attr_double(f.id, "steps") == 0);                   // not known to the writer
  CHECK(attr_double(f.id, "simulated_time") == 0.05);       // the last time written
  CHECK(attr_double(f.id, "wall_seconds") >= 0);
  CHECK(check_receivers(f.id, 4) == 4);
  check_snapshot(f.id, 1, rd);
  CHECK(check_xmf(dir, f.id, "result.xmf.part", "result.h5.part").size() == 2);
  CHECK(check_csv(dir, "receivers.csv.part") == 4);
}

TEST_CASE("broken bonds in result.xmf: a Polyline over the reference positions", "[output]") {
  const fs::path dir = fresh_dir("broken");
  const run_data rd;
  const std::vector<std::int32_t> pairs = {0, 1, 5, 6};  // two broken bonds in snapshot 1
  {
    result_writer w(dir, test_info(), test_receivers(), rd.id, rd.x0, rd.y0, rd.material);
    for (std::size_t k = 0; k < 2; ++k) {
      const std::vector<double> v(n_particles, 0.1 * double(k));  // the particles move
      add_sample_k(w, k, 3);
      snapshot_fields f{v, v, v, v, v, v, v, v, v, {}, true};
      if (k == 1) f.broken = pairs;
      w.add_snapshot(0.05 * double(k), f);
    }
    // while the run goes, the .part XMF names the .part HDF5 file
    h5_file part(dir / "result.h5.part");
    REQUIRE(part.id >= 0);
    CHECK(check_xmf(dir, part.id, "result.xmf.part", "result.h5.part").size() == 2);
    run_stats done;
    done.completed = true;
    w.finish(done);
  }
  h5_file f(dir / "result.h5");
  REQUIRE(f.id >= 0);
  CHECK(shape(f.id, "/particles/xyz0") == (std::vector<hsize_t>{n_particles, 3}));
  CHECK(shape(f.id, "/snapshots/000001/broken") == (std::vector<hsize_t>{2, 2}));
  CHECK(check_xmf(dir, f.id) == std::vector<double>{0.0, 0.05});
  const std::string text = slurp(dir / "result.xmf");
  CHECK(text.find("NumberOfElements=\"2\" NodesPerElement=\"2\"") != std::string::npos);
  CHECK(text.find("result.h5:/snapshots/000001/broken") != std::string::npos);
  CHECK(text.find("result.h5:/particles/xyz0") != std::string::npos);
  CHECK(text.find("result.h5.part") == std::string::npos);  // rewritten for the final name
  if (have_python_module("paraview.simple")) {  // both readers: 1 (the zero-length segment), 2 lines
    const std::string cmd = "/usr/bin/python3 " + (source_dir / "output" / "check_paraview.py").string() +
                            " " + (dir / "result.xmf").string() + " 2 " + std::to_string(n_particles) +
                            " --bonds 1,2";
    CHECK(std::system(cmd.c_str()) == 0);
  } else {
    WARN("no paraview in /usr/bin/python3: the broken bonds not opened in ParaView");
  }
}

TEST_CASE("a run without receivers or snapshots", "[output]") {
  const fs::path dir = fresh_dir("empty");
  const run_data rd;
  {
    result_writer w(dir, test_info(), {}, rd.id, rd.x0, rd.y0, rd.material);
    for (int k = 0; k < 3; ++k) w.add_sample(0.01 * k, {}, {}, {});
    run_stats done;
    done.completed = true;
    w.finish(done);
  }
  CHECK(slurp(dir / "receivers.csv") == "t [s]\n0\n0.01\n0.02\n");
  CHECK(!fs::exists(dir / "result.xmf"));  // written with the first snapshot
  CHECK(!fs::exists(dir / "result.xmf.part"));
  h5_file f(dir / "result.h5");
  REQUIRE(f.id >= 0);
  CHECK(shape(f.id, "/receivers/t") == std::vector<hsize_t>{3});
  CHECK(shape(f.id, "/receivers/acceleration") == (std::vector<hsize_t>{3, 0, 2}));
  CHECK(attr_double(f.id, "/snapshots", "count") == 0);
}

TEST_CASE("result_writer: bad arguments and I/O failures", "[output]") {
  const fs::path base = fresh_dir("errors");
  fs::create_directories(base);
  const run_data rd;
  auto make = [&](const fs::path& dir, std::vector<receiver_point> r = test_receivers()) {
    result_writer w(dir, test_info(), std::move(r), rd.id, rd.x0, rd.y0, rd.material);
  };
  auto message_of = [&](const fs::path& dir) {
    std::string msg;
    const std::string err = capture_stderr([&] {
      try {
        make(dir);
      } catch (const std::runtime_error& e) {
        msg = e.what();
      }
    });
    CHECK(err.empty());  // HDF5's own error stack is not printed
    return msg;
  };

  SECTION("output directory under a regular file") {
    std::ofstream(base / "file") << "x";
    const std::string msg = message_of(base / "file" / "out");
    CHECK_THAT(msg, Catch::Contains((base / "file" / "out").string()) &&
                        Catch::Contains("cannot create the directory"));
  }
  // the obstacles below are put in place after the directory was taken
  // (result_folder refuses a directory that already has files of these names)
  auto message_in = [&](const fs::path& dir, const fs::path& obstacle) {
    std::string msg;
    const std::string err = capture_stderr([&] {
      try {
        auto folder = result_folder::acquire(dir, false);
        fs::create_directories(obstacle);
        result_writer w(folder, test_info(), test_receivers(), rd.id, rd.x0, rd.y0, rd.material);
      } catch (const std::runtime_error& e) {
        msg = e.what();
      }
    });
    CHECK(err.empty());
    return msg;
  };
  SECTION("receivers.csv.part not writable") {
    const std::string msg = message_in(base / "csv", base / "csv" / "receivers.csv.part");
    CHECK_THAT(msg, Catch::Contains("receivers.csv.part") && Catch::Contains("cannot create the file"));
  }
  SECTION("result.h5.part not writable") {
    const std::string msg = message_in(base / "h5", base / "h5" / "result.h5.part");
    CHECK_THAT(msg, Catch::Contains((base / "h5" / "result.h5.part").string()) &&
                        Catch::Contains("cannot create the file"));
  }
  SECTION("a directory holding another run's files is refused, their files untouched") {
    const fs::path dir = base / "old";
    fs::create_directories(dir);
    std::ofstream(dir / "result.h5") << "old";
    const std::string msg = message_of(dir);
    CHECK_THAT(msg, Catch::Contains(dir.string()) && Catch::Contains("holds the results of an earlier run") &&
                        Catch::Contains("--overwrite"));
    CHECK(slurp(dir / "result.h5") == "old");
    CHECK(!fs::exists(dir / "result.h5.part"));
  }
  SECTION("result.xmf not replaceable") {
    const fs::path dir = base / "xmf";
    auto folder = result_folder::acquire(dir, false);
    fs::create_directories(dir / "result.xmf.part" / "occupied");  // rename over a non-empty directory fails
    result_writer w(folder, test_info(), test_receivers(), rd.id, rd.x0, rd.y0, rd.material);
    add_sample_k(w, 0, 3);
    try {
      add_snapshot_k(w, 0);
      FAIL("no exception");
    } catch (const std::runtime_error& e) {
      CHECK_THAT(e.what(), Catch::Contains("result.xmf"));
    }
  }
  SECTION("a second writer into the same directory") {
    const fs::path dir = base / "twice";
    result_writer w(dir, test_info(), test_receivers(), rd.id, rd.x0, rd.y0, rd.material);
    add_sample_k(w, 0, 3);
    const std::string msg = message_of(dir);
    CHECK_THAT(msg, Catch::Contains(dir.string()) && Catch::Contains("in use by another mpsquake run"));
    add_sample_k(w, 1, 3);  // the first writer's files untouched
    run_stats done;
    done.completed = true;
    w.finish(done);
    CHECK(check_csv(dir) == 2);
  }
  SECTION("bad arguments") {
    CHECK_THROWS_AS(make(base / "a", {{"a,b", 0, 0}}), std::invalid_argument);
    CHECK_THROWS_AS(make(base / "a", {{"a", 0, 0}, {"a", 1, 1}}), std::invalid_argument);
    CHECK_THROWS_AS(make(base / "a", {{"", 0, 0}}), std::invalid_argument);
    const std::vector<double> short_x0(rd.x0.begin(), rd.x0.end() - 1);
    CHECK_THROWS_AS(result_writer(base / "a", test_info(), test_receivers(), rd.id, short_x0, rd.y0,
                                  rd.material),
                    std::invalid_argument);
    result_writer w(base / "b", test_info(), test_receivers(), rd.id, rd.x0, rd.y0, rd.material);
    const std::vector<double> five(5, 0.0), six(6, 0.0);
    CHECK_THROWS_AS(w.add_sample(0, five, six, six), std::invalid_argument);
    const std::vector<double> few(10, 0.0), all(n_particles, 0.0);
    snapshot_fields sf{all, all, all, all, all, all, all, few, all, {}, false};
    CHECK_THROWS_WITH(w.add_snapshot(0, sf), Catch::Contains("syy"));
  }
}

// ------------------------------------------------------------ kill test

