#include "emdem/scenario/sweep.hpp"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include <fmt/format.h>

#include "emdem/core/error.hpp"
#include "emdem/io/case.hpp"
#include "emdem/io/output.hpp"
#include "emdem/scenario/runner.hpp"
#include "emdem/util/csv.hpp"
#include "emdem/util/files.hpp"
#include "emdem/util/section.hpp"
#include "emdem/util/svg_plot.hpp"

namespace emdem {

namespace fs = std::filesystem;

namespace {

using K = KeyKind;
namespace d = dims;

const KeyTable kSweep{"sweep", nullptr, {
    {"base", K::String, d::none, "", "", "the base case file, relative to the sweep file"},
    {"out", K::String, d::none, "=out/ + the sweep file's stem", "", "folder of the members' runs, summary.csv and the plots"},
    {"jobs", K::Integer, d::none, "=the cores / threads", "> 0", "members run at once"},
    {"threads", K::Integer, d::none, "1", "> 0", "OpenMP threads each member runs on (a full-size member on 2 cores: jobs = 1, threads = 2)"},
    {"from", K::String, d::none, "\"\"", "", "a checkpoint every member starts from instead of its case's particles (emdem run --from), relative to the working folder as out is: out/samples/Iso/stage2_shear.bin"},
    {"set", K::Table, d::none, "{}", "", "case keys set in every member: { \"stages[2].walls[0].angular_velocity\" = \"100 deg/s\" }"},
    {"columns", K::Strings, d::none, "", "", "series columns summarised per member: mean and max over the window, and the final value"},
    {"window_column", K::String, d::none, "\"\"", "", "the summary's rows are those where this column is at least window_from (every row when empty)"},
    {"window_from", K::Number, d::none, "0", "", "see window_column"},
    {"plot_x", K::String, d::none, "\"time_s\"", "", "x column of the family plots"},
    {"plot_y", K::String, d::none, "=the first of columns", "", "y column of the family plots"},
    {"families", K::Tables, d::none, "", "", "[[sweep.families]]: the families of members"},
}};
const KeyTable kFamilies{"sweep.families", nullptr, {
    {"name", K::String, d::none, "", "", "names the family's plot, FAMILY.svg"},
    {"title", K::String, d::none, "=name", "", "the plot's title (the thesis figure it answers, say)"},
    {"key", K::String, d::none, "\"\"", "", "the case key each member's value sets (\"clusters[0].bond.tensile_strength\")"},
    {"set", K::Table, d::none, "{}", "", "case keys set in every member of this family (after the sweep's set, before the member's)"},
    {"members", K::Tables, d::none, "", "", "the members: name, value, set, thesis"},
}};
const KeyTable kMembers{"sweep.families.members", nullptr, {
    {"name", K::String, d::none, "", "", "unique in the sweep; names its run folder"},
    {"value", K::Value, d::none, "=(none)", "", "the family key's value in this member, as the case would write it (\"1e7 Pa\")"},
    {"set", K::Table, d::none, "{}", "", "further case keys of this member: { \"clusters[0].count\" = 8 }"},
    {"thesis", K::Table, d::none, "{}", "", "the thesis' values of series columns, { cot = 0.30 }: written in the summary and drawn in the plot"},
}};
const KeyTableRegistrar kRegistered[] = {KeyTableRegistrar{kSweep}, KeyTableRegistrar{kFamilies},
                                         KeyTableRegistrar{kMembers}};

// One segment of a key path: a table key and the array indices after it ("walls[0]").
struct Segment {
  std::string name;
  std::vector<std::size_t> index;
};

std::vector<Segment> parse_path(const std::string& key, const std::string& where) {
  std::vector<Segment> out;
  std::size_t pos = 0;
  while (pos <= key.size()) {
    const std::size_t dot = key.find('.', pos);
    const std::string part = key.substr(pos, dot == std::string::npos ? std::string::npos : dot - pos);
    Segment s;
    const std::size_t br = part.find('[');
    s.name = part.substr(0, br);
    if (s.name.empty()) throw Error(where, "key '" + key + "' has an empty part", "write it as table.key or table[0].key");
    for (std::size_t b = br; b != std::string::npos; b = part.find('[', b + 1)) {
      const std::size_t e = part.find(']', b);
      if (e == std::string::npos) throw Error(where, "key '" + key + "' has an unclosed [", "write it as table[0].key");
      const std::string n = part.substr(b + 1, e - b - 1);
      if (n.empty() || n.find_first_not_of("0123456789") != std::string::npos)
        throw Error(where, "key '" + key + "': '[" + n + "]' is not an index", "write table[0].key");
      s.index.push_back(std::stoul(n));
    }
    out.push_back(s);
    if (dot == std::string::npos) break;
    pos = dot + 1;
  }
  return out;
}

// Sets key (a path of tables and array entries) of root to a copy of value. Missing plain
// tables on the way are created; a missing array entry is an error.
void set_key(toml::table& root, const std::string& key, const toml::node& value, const std::string& where) {
  const std::vector<Segment> path = parse_path(key, where);
  toml::table* t = &root;
  auto missing = [&](const std::string& what) {
    return Error(where, "the base case has no " + what + " for key '" + key + "'", "check the key against the base case");
  };
  for (std::size_t k = 0; k < path.size(); ++k) {
    const Segment& s = path[k];
    const bool last = k + 1 == path.size();
    if (last && s.index.empty()) {
      value.visit([&](const auto& v) { t->insert_or_assign(s.name, v); });
      return;
    }
    toml::node* n = t->get(s.name);
    if (!n) {
      if (!s.index.empty()) throw missing("'" + s.name + "'");
      n = &t->insert_or_assign(s.name, toml::table{}).first->second;
    }
    for (std::size_t j = 0; j < s.index.size(); ++j) {
      toml::array* a = n->as_array();
      if (!a || s.index[j] >= a->size()) throw missing(fmt::format("entry {} of '{}'", s.index[j], s.name));
      if (last && j + 1 == s.index.size()) {
        value.visit([&](const auto& v) { a->replace(a->begin() + static_cast<std::ptrdiff_t>(s.index[j]), v); });
        return;
      }
      n = a->get(s.index[j]);
    }
    t = n->as_table();
    if (!t) throw Error(where, "'" + s.name + "' in key '" + key + "' is not a table", "check the key against the base case");
  }
}

std::string toml_text(const toml::table& t) {
  std::ostringstream os;
  os << t << "\n";
  return os.str();
}

// A value as a summary cell: strings without their quotes, arrays as [a b c], no commas.
std::string value_text(const toml::node* n) {
  if (!n) return "";
  if (auto s = n->value<std::string>()) return *s;
  if (n->is_floating_point()) return fmt::format("{}", n->value<double>().value_or(0.0));  // shortest: 0.99, not 0.98999...
  std::string out;
  if (const toml::array* a = n->as_array()) {
    out = "[";
    for (std::size_t k = 0; k < a->size(); ++k) out += (k ? " " : "") + value_text(a->get(k));
    out += "]";
  } else {
    std::ostringstream os;
    n->visit([&](const auto& v) { os << v; });
    out = os.str();
  }
  std::replace(out.begin(), out.end(), ',', ';');
  return out;
}

struct Member {
  std::string family, name, key, value;
  std::size_t run = 0;
  std::vector<std::pair<std::string, double>> thesis;
};

struct Family {
  std::string name, title;
  std::vector<std::size_t> members;
};

struct Run {
  std::string name, dir, text;
  std::vector<std::string> members;  // the members whose case this is, in file order
  // the case keys the sweep file sets for it, each with the place in the file that sets it
  std::vector<std::pair<std::string, std::string>> sets;
  enum class State { Pending, Finished, Failed, Elsewhere } state = State::Pending;  // Elsewhere: another process runs it
};

struct Series {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  int column(const std::string& c) const {
    for (std::size_t k = 0; k < header.size(); ++k)
      if (header[k] == c) return static_cast<int>(k);
    return -1;
  }
};

Series read_series(const std::string& path) {
  Series s;
  std::ifstream f(path);
  std::string line;
  if (!std::getline(f, line)) return s;
  s.header = split_fields(line);
  while (std::getline(f, line)) {
    const auto fields = split_fields(line);
    if (fields.size() != s.header.size()) continue;  // a row being written
    std::vector<double> r(fields.size());
    for (std::size_t k = 0; k < fields.size(); ++k) r[k] = parse_number(fields[k], path);
    s.rows.push_back(std::move(r));
  }
  return s;
}


// The file in a member's run folder that says its last run failed (its text: the exit status),
// so that a later sweep or --summary-only reports it so; removed when the run is tried again.
const char* const kFailedFile = "failed";

class Sweep {
 public:
  explicit Sweep(const SweepOptions& opt) : opt_(opt) { read(); }

  int run() {
    if (!opt_.summary_only) launch();
    write_summary();
    int failed = 0;
    for (const Run& r : runs_) failed += r.state == Run::State::Failed;
    return failed ? 1 : 0;
  }

 private:
  void read() {
    const std::string& file = opt_.file;
    std::string text;
    if (!read_file(file, text)) throw Error(file, "cannot open the sweep file", "give the path of a sweep file (docs/cases.md)");
    const toml::table top = parse_toml(text, file);
    for (const auto& [k, v] : top)
      if (k.str() != "sweep")
        throw Error(file + ":" + std::to_string(v.source().begin.line), "unknown table '" + std::string(k.str()) + "'",
                    "a sweep file has only [sweep] and [[sweep.families]]");
    const toml::node* sn = top.get("sweep");
    if (!sn || !sn->is_table()) throw Error(file, "has no [sweep] table", "start it with [sweep] and base = \"case.toml\"");
    const Section sw(sn->as_table(), "sweep", file, static_cast<int>(sn->source().begin.line));
    const fs::path here = fs::path(file).parent_path();
    const std::string base = (here / sw.str("base")).lexically_normal().string();
    out_ = !opt_.out.empty() ? opt_.out : sw.str("out", "out/" + fs::path(file).stem().string());
    threads_ = static_cast<int>(sw.integer("threads"));
    from_ = sw.str("from");
    if (!from_.empty() && !opt_.summary_only && !fs::is_regular_file(from_))
      throw sw.error("from", "no checkpoint " + from_ + " (from the working folder " + fs::current_path().string() + ")",
                     "run what writes it first (the sweep or case that prepares the state), or give its path");
    const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    const int file_jobs = sw.has("jobs") ? static_cast<int>(sw.integer("jobs")) : 0;  // read even when --jobs wins
    jobs_ = opt_.jobs > 0 ? opt_.jobs : file_jobs > 0 ? file_jobs : std::max(1, cores / threads_);
    columns_ = sw.strings("columns");
    if (columns_.empty()) throw sw.error("columns", "is empty", "name the series columns to summarise, e.g. [\"cot\"]");
    window_column_ = sw.str("window_column");
    window_from_ = sw.number("window_from");
    plot_x_ = sw.str("plot_x");
    plot_y_ = sw.str("plot_y", columns_.front());
    const toml::node* common = sw.raw("set");
    std::string base_text;
    if (!read_file(base, base_text)) throw sw.error("base", "cannot open " + base, "give the base case's path relative to the sweep file");
    const toml::table base_tree = parse_toml(base_text, base);
    // every member's run folder is out/NAME: its files are found from there
    const std::string files =
        fs::absolute(fs::path(base).parent_path()).lexically_normal().lexically_relative(fs::absolute(fs::path(out_) / "x").lexically_normal()).string();
    std::map<std::string, std::size_t> run_of_text;
    std::vector<toml::table> trees;  // each run's case, without its name
    std::set<std::string> names;
    for (const Section& fam_s : sw.tables("families")) {
      Family fam;
      fam.name = fam_s.str("name");
      fam.title = fam_s.str("title", fam.name);
      const std::string key = fam_s.str("key");
      const toml::node* family_set = fam_s.raw("set");
      for (const Section& ms : fam_s.tables("members")) {
        Member m;
        m.family = fam.name;
        m.name = ms.str("name");
        m.key = key;
        if (!names.insert(m.name).second) throw ms.error("name", "'" + m.name + "' names two members", "give each member its own name");
        if (m.name.find_first_of("/\\ ") != std::string::npos || m.name == "." || m.name == "..")
          throw ms.error("name", "'" + m.name + "' cannot name a folder", "use letters, digits, '.', '-' and '_'");
        toml::table tree = base_tree;
        std::vector<std::pair<std::string, std::string>> sets;
        auto apply = [&](const toml::node* set, const Section& where, const char* k) {
          if (!set) return;
          for (const auto& [sk, sv] : *set->as_table()) {
            set_key(tree, std::string(sk.str()), sv, where.where(k));
            sets.emplace_back(std::string(sk.str()), where.where(k));
          }
        };
        apply(common, sw, "set");
        apply(family_set, fam_s, "set");
        const toml::node* value = ms.raw("value");
        if (!key.empty() && !value) throw ms.error("value", "is missing", "give the value of " + key + " in this member");
        if (key.empty() && value) throw ms.error("value", "is given but the family has no key", "add key = \"...\" to the family, or use set");
        if (value) {
          set_key(tree, key, *value, ms.where("value"));
          sets.emplace_back(key, ms.where("value"));
        }
        m.value = value_text(value);
        apply(ms.raw("set"), ms, "set");
        if (const toml::node* th = ms.raw("thesis"))
          for (const auto& [tk, tv] : *th->as_table()) {
            const auto x = tv.value<double>();
            if (!x) throw ms.error("thesis", "'" + std::string(tk.str()) + "' is not a number", "give the thesis' value as a number");
            m.thesis.emplace_back(std::string(tk.str()), *x);
          }
        ms.finish();
        set_key(tree, "simulation.file_directory", toml::value<std::string>(files), sw.where("base"));
        const std::string same = toml_text(tree);  // members with the same case share one run
        auto it = run_of_text.find(same);
        if (it == run_of_text.end()) {
          it = run_of_text.emplace(same, runs_.size()).first;
          runs_.emplace_back();
          runs_.back().sets = sets;
          trees.push_back(tree);
        }
        runs_[it->second].members.push_back(m.name);
        m.run = it->second;
        fam.members.push_back(members_.size());
        members_.push_back(m);
      }
      fam_s.finish();
      families_.push_back(fam);
    }
    sw.finish();
    if (members_.empty()) throw sw.error("families", "has no members", "add [[sweep.families]] with members = [...]");
    for (const std::string& name : opt_.only)
      if (!names.count(name)) {
        std::string all;
        for (const Member& m : members_) all += (all.empty() ? "" : ", ") + m.name;
        throw Error("--only " + name, "names no member of " + file, "give one of " + all);
      }
    // A shared run is named after the first of its members whose folder already holds it (so
    // that reordering the file keeps finished runs), else after its first member.
    for (std::size_t k = 0; k < runs_.size(); ++k) {
      Run& r = runs_[k];
      auto text_for = [&](const std::string& name) {
        toml::table t = trees[k];
        set_key(t, "simulation.name", toml::value<std::string>(name), sw.where("base"));
        return fmt::format("# emdem sweep {}: {}, from {}\n", file, name, base) + toml_text(t);
      };
      r.name = r.members.front();
      for (const std::string& name : r.members) {
        std::string old;
        if (read_file((fs::path(out_) / name / "case.toml").string(), old) && old == text_for(name)) {
          r.name = name;
          break;
        }
      }
      r.dir = (fs::path(out_) / r.name).string();
      r.text = text_for(r.name);
    }
    for (Run& r : runs_) {
      const std::vector<std::string> series = prepare(r);
      // a column the member's series lacks would leave its summary or plot empty after the whole run
      auto need = [&](const char* key, const std::string& column) {
        if (!column.empty() && std::find(series.begin(), series.end(), column) == series.end())
          throw sw.error(key, fmt::format("'{}' is not a column of member {}'s series.csv", column, r.name),
                         fmt::format("name one of {}", fmt::join(series, ", ")));
      };
      for (const std::string& c : columns_) need("columns", c);
      need("window_column", window_column_);
      need("plot_x", plot_x_);
      need("plot_y", plot_y_);
    }
  }

  // Checks the member's case (before anything runs), finds what its folder already holds, and
  // returns the columns its series will have.
  std::vector<std::string> prepare(Run& r) {
    const std::string path = (fs::path(r.dir) / "case.toml").string();
    std::vector<std::string> series;
    try {
      series = parse_case(r.text, path).output.series_columns;
    } catch (const Error& e) {
      // an error at a key the sweep file sets (or inside a table it sets) is that line's
      const std::string bad = Section::key_of(e.where());
      for (auto it = r.sets.rbegin(); it != r.sets.rend(); ++it) {
        const std::string& k = it->first;
        if (!bad.empty() && bad.compare(0, k.size(), k) == 0 && (bad.size() == k.size() || bad[k.size()] == '.' || bad[k.size()] == '['))
          throw Error(it->second, "sets " + k + " of member " + r.name + "'s case, where it is not valid: " + e.what());
      }
      throw Error("sweep member " + r.name + " (its values or the base case)", std::string("its case is not valid: ") + e.what());
    }
    std::string old;
    if (read_file(path, old)) {
      if (old != r.text)
        throw Error(path, "holds the run of another case than member " + r.name + "'s",
                    "delete " + r.dir + " to run the member afresh, or restore the sweep file and base case");
    } else if (!opt_.summary_only) {
      fs::create_directories(r.dir);
      atomic_write(path, r.text);
    }
    // the state a member started from belongs to its run as much as its case does
    const std::string from_file = (fs::path(r.dir) / "from.txt").string(), from = from_.empty() ? "" : from_ + "\n";
    std::string old_from;
    const bool had_from = read_file(from_file, old_from);
    if (had_from ? old_from != from : !from.empty() && fs::exists(fs::path(r.dir) / "series.csv"))
      throw Error(r.dir, "holds a run of member " + r.name + " from another starting state than the sweep's from (" +
                             (had_from ? old_from.substr(0, old_from.size() - 1) : std::string("its case's own particles")) + ")",
                  "delete " + r.dir + " to run the member afresh, or restore the sweep file's from");
    if (!had_from && !from.empty() && !opt_.summary_only) atomic_write(from_file, from);
    if (fs::exists(fs::path(r.dir) / kFinishedFile)) r.state = Run::State::Finished;
    else if (fs::exists(fs::path(r.dir) / kFailedFile)) r.state = Run::State::Failed;
    return series;
  }

  pid_t start(const Run& r) {
    fs::remove(fs::path(r.dir) / kFailedFile);  // tried again
    std::vector<std::string> args{"emdem", "run"};
    const std::string ckpt = latest_checkpoint(r.dir);
    if (ckpt.empty()) args.push_back((fs::path(r.dir) / "case.toml").string());
    if (ckpt.empty() && !from_.empty()) args.insert(args.end(), {"--from", from_});
    else args.insert(args.end(), {"--restart", ckpt});
    args.insert(args.end(), {"--threads", std::to_string(threads_), "--out", r.dir});
    if (opt_.progress) fmt::print("{} {}\n", ckpt.empty() ? "start " : "resume", r.name);
    std::fflush(stdout);
    const std::string log = (fs::path(r.dir) / "log.txt").string();
    const pid_t parent = getpid();
    const pid_t pid = fork();
    if (pid < 0) throw Error("sweep", "cannot start a run (fork failed)", "free some memory or processes");
    if (pid == 0) {
      prctl(PR_SET_PDEATHSIG, SIGTERM);  // a killed sweep takes its runs with it
      if (getppid() != parent) _exit(1);
      const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
      if (fd >= 0) {
        dup2(fd, 1);
        dup2(fd, 2);
        close(fd);
      }
      std::vector<char*> argv;
      for (std::string& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      execv("/proc/self/exe", argv.data());
      _exit(127);
    }
    return pid;
  }

  void launch() {
    std::deque<std::size_t> todo;
    for (std::size_t k = 0; k < runs_.size(); ++k)
      if (runs_[k].state != Run::State::Finished && selected(runs_[k])) todo.push_back(k);
    std::map<pid_t, std::pair<std::size_t, std::chrono::steady_clock::time_point>> running;
    while (!todo.empty() || !running.empty()) {
      while (static_cast<int>(running.size()) < jobs_ && !todo.empty()) {
        const std::size_t k = todo.front();
        todo.pop_front();
        // a member another process runs (a second sweep of the same file, or a run by hand into
        // its folder) is left to it: this sweep takes the members nobody runs
        if (const long pid = FolderLock::holder(runs_[k].dir)) {
          elsewhere(runs_[k], pid);
          continue;
        }
        running[start(runs_[k])] = {k, std::chrono::steady_clock::now()};
      }
      int status = 0;
      const pid_t pid = waitpid(-1, &status, 0);
      if (pid < 0) break;
      auto it = running.find(pid);
      if (it == running.end()) continue;
      Run& r = runs_[it->second.first];
      const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - it->second.second).count();
      running.erase(it);
      if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
        r.state = Run::State::Finished;  // the run wrote its folder's kFinishedFile
        if (opt_.progress) fmt::print("done   {} ({:.0f} s)\n", r.name, secs);
      } else if (const long holder = FolderLock::holder(r.dir)) {  // another process took the folder first
        elsewhere(r, holder);
      } else {
        r.state = Run::State::Failed;
        const std::string how = WIFEXITED(status) ? fmt::format("exit {}", WEXITSTATUS(status)) : std::string("killed");
        atomic_write((fs::path(r.dir) / kFailedFile).string(), how + "\n");
        fmt::print("failed {} ({}): see {}/log.txt\n", r.name, how, r.dir);
      }
      std::fflush(stdout);
      write_summary();
    }
  }

  // Whether --only (when given) names one of the run's members.
  bool selected(const Run& r) const {
    if (opt_.only.empty()) return true;
    for (const std::string& name : r.members)
      if (std::find(opt_.only.begin(), opt_.only.end(), name) != opt_.only.end()) return true;
    return false;
  }

  void elsewhere(Run& r, long pid) {
    r.state = Run::State::Elsewhere;
    fmt::print("busy   {}: process {} runs it (this sweep leaves it; `emdem sweep FILE --summary-only` "
               "once it ends)\n", r.name, pid);
    std::fflush(stdout);
  }

  void write_summary() {
    std::vector<std::string> thesis_keys;
    for (const Member& m : members_)
      for (const auto& [k, v] : m.thesis)
        if (std::find(thesis_keys.begin(), thesis_keys.end(), k) == thesis_keys.end()) thesis_keys.push_back(k);
    std::string csv = "family,member,run,status,key,value,rows";
    for (const std::string& c : columns_) csv += fmt::format(",{0}_mean,{0}_max,{0}_final", c);
    for (const std::string& k : thesis_keys) csv += ",thesis_" + k;
    csv += "\n";
    // a finished run's series is read once, not again at every later member's end
    std::map<std::size_t, Series>& series = series_;
    for (std::size_t k = 0; k < runs_.size(); ++k)
      if (runs_[k].state == Run::State::Finished && !series.count(k))
        series[k] = read_series((fs::path(runs_[k].dir) / "series.csv").string());
    auto window = [&](const Series& s) {
      std::vector<std::size_t> rows;
      const int wc = window_column_.empty() ? -1 : s.column(window_column_);
      for (std::size_t i = 0; i < s.rows.size(); ++i)
        if (window_column_.empty() || (wc >= 0 && s.rows[i][wc] >= window_from_)) rows.push_back(i);
      return rows;
    };
    for (const Member& m : members_) {
      const Run& r = runs_[m.run];
      const char* status = r.state == Run::State::Finished    ? "finished"
                           : r.state == Run::State::Failed    ? "failed"
                           : r.state == Run::State::Elsewhere ? "running elsewhere"
                                                              : "pending";
      csv += fmt::format("{},{},{},{},{},{}", m.family, m.name, r.name, status, m.key, m.value);
      auto it = series.find(m.run);
      const std::vector<std::size_t> rows = it != series.end() ? window(it->second) : std::vector<std::size_t>{};
      csv += fmt::format(",{}", rows.size());
      for (const std::string& c : columns_) {
        const int col = it != series.end() ? it->second.column(c) : -1;
        if (col < 0 || rows.empty()) {
          csv += ",,,";
          continue;
        }
        double sum = 0, mx = -INFINITY;
        std::size_t n = 0;
        for (std::size_t i : rows) {
          const double v = it->second.rows[i][col];
          if (!std::isfinite(v)) continue;
          sum += v;
          mx = std::max(mx, v);
          ++n;
        }
        const double last = it->second.rows[rows.back()][col];
        csv += n ? fmt::format(",{:.9g},{:.9g},{:.9g}", sum / n, mx, last) : fmt::format(",,,{:.9g}", last);
      }
      for (const std::string& k : thesis_keys) {
        auto t = std::find_if(m.thesis.begin(), m.thesis.end(), [&](const auto& p) { return p.first == k; });
        csv += t != m.thesis.end() ? fmt::format(",{:.9g}", t->second) : ",";
      }
      csv += "\n";
    }
    fs::create_directories(out_);
    atomic_write((fs::path(out_) / "summary.csv").string(), csv);
    for (const Family& f : families_) {
      LinePlot p;
      p.title = f.title;
      p.x_label = plot_x_;
      p.y_label = plot_y_;
      for (std::size_t mi : f.members) {
        const Member& m = members_[mi];
        auto it = series.find(m.run);
        const int cx = it != series.end() ? it->second.column(plot_x_) : -1;
        const int cy = it != series.end() ? it->second.column(plot_y_) : -1;
        PlotCurve c;
        c.label = m.value.empty() ? m.name : m.name + ": " + m.value;
        if (cx >= 0 && cy >= 0)
          for (std::size_t i : window(it->second)) {
            c.x.push_back(it->second.rows[i][cx]);
            c.y.push_back(it->second.rows[i][cy]);
          }
        for (const auto& [k, v] : m.thesis)
          if (k == plot_y_) p.levels.push_back({m.name + " thesis", v, static_cast<int>(p.curves.size())});
        p.curves.push_back(std::move(c));
      }
      atomic_write((fs::path(out_) / (f.name + ".svg")).string(), svg_line_plot(p));
    }
    if (opt_.progress) fmt::print("summary: {}/summary.csv and {} plot(s)\n", out_, families_.size());
  }

  SweepOptions opt_;
  std::string out_;
  int jobs_ = 1;
  int threads_ = 1;
  std::string from_;  // the state every member starts from ("": their own particles)
  std::vector<std::string> columns_;
  std::string window_column_, plot_x_, plot_y_;
  double window_from_ = 0;
  std::vector<Member> members_;
  std::vector<Family> families_;
  std::vector<Run> runs_;
  std::map<std::size_t, Series> series_;  // of the finished runs, by run
};

}  // namespace

std::string set_case_key(const std::string& text, const std::string& key, const std::string& value) {
  toml::table t = parse_toml(text, "case");
  const toml::table v = parse_toml("v = " + value, "value");
  set_key(t, key, *v.get("v"), "set_case_key");
  return toml_text(t);
}

int sweep_command(const SweepOptions& opt) { return Sweep(opt).run(); }

}  // namespace emdem
