#include "dtr/coach/coach_store.hpp"

#include <sqlite3.h>
#include <sys/stat.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <sstream>

namespace dtr::coach {
namespace {

// Schema history. Index v holds the SQL that takes a database from version v - 1 to v; a
// released entry is never edited, a change is a new entry (and kSchemaVersion + 1).
// v1: the paper (students, per-figure counts, sessions, practices).
// v2: forgiveness (effective practice counts, time of the last practice).
// v3: no practice lost (figure-end identity of a practice, figure_losses, the inbox of
//     `dtr-coach run`, the handled horizon).
const std::array<const char*, CoachStore::kSchemaVersion + 1> kMigrations = {
    nullptr,
    R"sql(
CREATE TABLE students(
  id INTEGER PRIMARY KEY,
  name TEXT NOT NULL UNIQUE,
  created_ns INTEGER NOT NULL,
  practices INTEGER NOT NULL DEFAULT 0,
  cps REAL NOT NULL DEFAULT 0,
  cps_raw REAL NOT NULL DEFAULT 0,
  cps_sum REAL NOT NULL DEFAULT 0,
  baseline_kd_x REAL, baseline_kd_y REAL, baseline_kd_phi REAL, baseline_kf REAL);
CREATE TABLE figure_progress(
  student_id INTEGER NOT NULL REFERENCES students(id),
  figure TEXT NOT NULL,
  practices INTEGER NOT NULL,
  PRIMARY KEY(student_id, figure));
CREATE TABLE sessions(
  id INTEGER PRIMARY KEY,
  student_id INTEGER NOT NULL REFERENCES students(id),
  started_ns INTEGER NOT NULL,
  ended_ns INTEGER,
  mode TEXT NOT NULL,
  n_blue INTEGER NOT NULL DEFAULT 0,
  n_green INTEGER NOT NULL DEFAULT 0,
  n_yellow INTEGER NOT NULL DEFAULT 0,
  n_orange INTEGER NOT NULL DEFAULT 0,
  n_grey INTEGER NOT NULL DEFAULT 0,
  accuracy REAL NOT NULL DEFAULT 0);
CREATE TABLE practices(
  id INTEGER PRIMARY KEY,
  student_id INTEGER NOT NULL REFERENCES students(id),
  session_id INTEGER NOT NULL REFERENCES sessions(id),
  practice INTEGER NOT NULL,
  figure TEXT NOT NULL,
  n INTEGER NOT NULL,
  error REAL NOT NULL,
  samples INTEGER NOT NULL,
  l1 REAL NOT NULL, l2 REAL NOT NULL, l3 REAL NOT NULL, l4 REAL NOT NULL,
  zone TEXT NOT NULL,
  z REAL NOT NULL,
  cps REAL NOT NULL,
  cps_raw REAL NOT NULL,
  colour TEXT NOT NULL,
  gamma_star REAL NOT NULL,
  gamma REAL NOT NULL,
  kd_x REAL NOT NULL, kd_y REAL NOT NULL, kd_phi REAL NOT NULL, kf REAL NOT NULL,
  accuracy REAL NOT NULL,
  stamp_ns INTEGER NOT NULL,
  UNIQUE(student_id, practice));
CREATE INDEX practices_by_session ON practices(session_id);
CREATE INDEX sessions_by_student ON sessions(student_id);
)sql",
    R"sql(
ALTER TABLE students ADD COLUMN last_practice_ns INTEGER;
UPDATE students SET last_practice_ns =
  (SELECT max(p.stamp_ns) FROM practices p WHERE p.student_id = students.id);
ALTER TABLE figure_progress ADD COLUMN effective REAL;
UPDATE figure_progress SET effective = practices;
ALTER TABLE practices ADD COLUMN n_effective REAL;
UPDATE practices SET n_effective = n;
ALTER TABLE practices ADD COLUMN forgiveness REAL NOT NULL DEFAULT 1;
)sql",
    R"sql(
ALTER TABLE practices ADD COLUMN event_source TEXT;
ALTER TABLE practices ADD COLUMN figure_index INTEGER;
ALTER TABLE practices ADD COLUMN missed INTEGER NOT NULL DEFAULT 0;
CREATE UNIQUE INDEX practices_by_event ON practices(event_source, stamp_ns)
  WHERE event_source IS NOT NULL;
CREATE TABLE figure_losses(
  id INTEGER PRIMARY KEY,
  student_id INTEGER NOT NULL REFERENCES students(id),
  session_id INTEGER NOT NULL REFERENCES sessions(id),
  event_source TEXT NOT NULL,
  stamp_ns INTEGER NOT NULL,
  figure INTEGER NOT NULL,
  figure_index INTEGER NOT NULL,
  start_ns INTEGER,
  samples INTEGER NOT NULL,
  reason TEXT NOT NULL,
  recorded_ns INTEGER NOT NULL,
  UNIQUE(event_source, stamp_ns));
CREATE TABLE inbox(
  id INTEGER PRIMARY KEY,
  student_id INTEGER NOT NULL REFERENCES students(id),
  kind INTEGER NOT NULL,
  stamp_ns INTEGER NOT NULL,
  payload BLOB NOT NULL);
CREATE INDEX inbox_by_student ON inbox(student_id, stamp_ns);
CREATE TABLE handled(
  id INTEGER PRIMARY KEY CHECK(id = 1),
  horizon_ns INTEGER NOT NULL);
)sql",
};

std::string errmsg(sqlite3* db) { return db ? sqlite3_errmsg(db) : "out of memory"; }

class Stmt {
 public:
  Stmt() = default;
  Stmt(sqlite3* db, const char* sql) {
    if (sqlite3_prepare_v3(db, sql, -1, SQLITE_PREPARE_PERSISTENT, &s_, nullptr) != SQLITE_OK) {
      throw StoreError(errmsg(db) + " (preparing: " + sql + ")");
    }
  }
  ~Stmt() { sqlite3_finalize(s_); }
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;
  Stmt(Stmt&& o) noexcept : s_(o.s_) { o.s_ = nullptr; }
  Stmt& operator=(Stmt&& o) noexcept {
    std::swap(s_, o.s_);
    return *this;
  }
  sqlite3_stmt* get() const { return s_; }
  // Resets and clears bindings for the next use.
  void reset() const {
    sqlite3_reset(s_);
    sqlite3_clear_bindings(s_);
  }
  void bind(int i, double v) const { sqlite3_bind_double(s_, i, v); }
  void bind(int i, std::int64_t v) const { sqlite3_bind_int64(s_, i, v); }
  void bind(int i, const char* v) const { sqlite3_bind_text(s_, i, v, -1, SQLITE_TRANSIENT); }
  void bind_blob(int i, const std::uint8_t* p, std::size_t n) const {
    sqlite3_bind_blob64(s_, i, p, n, SQLITE_TRANSIENT);
  }
  void bind_null(int i) const { sqlite3_bind_null(s_, i); }
  int step() const { return sqlite3_step(s_); }

 private:
  sqlite3_stmt* s_ = nullptr;
};

std::int64_t i64(std::uint64_t v) { return static_cast<std::int64_t>(v); }

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::int64_t kI64Max = std::numeric_limits<std::int64_t>::max();

std::string g(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

// Reads one row's columns with the checks of issue 18 item 5: every value has the type its
// column declares, is finite, and is in its allowed range; anything else is a StoreError
// naming the file, the student, the table and column, the value and the allowed range.
class RowCheck {
 public:
  RowCheck(sqlite3_stmt* q, const std::string& path, std::string student, const char* table)
      : q_(q), path_(path), student_(std::move(student)), table_(table) {}

  void set_student(std::string s) { student_ = std::move(s); }

  [[noreturn]] void bad(int c, const char* column, const std::string& allowed) const {
    throw StoreError(path_ + ": student '" + student_ + "': " + table_ + "." + column + " = " +
                     shown(c) + " is not allowed (allowed: " + allowed +
                     "); refusing to use this student's record (repair the row or restore a "
                     "backup of the database)");
  }
  bool null(int c) const { return sqlite3_column_type(q_, c) == SQLITE_NULL; }

  std::int64_t integer(int c, const char* column, std::int64_t lo, std::int64_t hi) const {
    const std::string allowed = "an INTEGER in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    if (sqlite3_column_type(q_, c) != SQLITE_INTEGER) bad(c, column, allowed);
    const std::int64_t v = sqlite3_column_int64(q_, c);
    if (v < lo || v > hi) bad(c, column, allowed);
    return v;
  }
  std::optional<std::int64_t> opt_integer(int c, const char* column, std::int64_t lo,
                                          std::int64_t hi) const {
    if (null(c)) return std::nullopt;
    return integer(c, column, lo, hi);
  }
  // A REAL column (an integer value is a number too: SQLite may store 2.0 as 2).
  // `slack`: rounding allowed beyond the bounds (the message shows the bounds themselves).
  double real(int c, const char* column, double lo, double hi, bool lo_open = false,
              double slack = 0.0) const {
    const std::string allowed = std::string("a finite REAL in ") + (lo_open ? "(" : "[") +
                                (lo == -kInf ? "-inf" : g(lo)) + ", " + (hi == kInf ? "inf" : g(hi)) +
                                "]";
    const int t = sqlite3_column_type(q_, c);
    if (t != SQLITE_FLOAT && t != SQLITE_INTEGER) bad(c, column, allowed);
    const double v = sqlite3_column_double(q_, c);
    if (!std::isfinite(v) || v < lo - slack || v > hi + slack || (lo_open && v <= lo)) {
      bad(c, column, allowed);
    }
    return v;
  }
  std::optional<double> opt_real(int c, const char* column, double lo, double hi,
                                 bool lo_open = false) const {
    if (null(c)) return std::nullopt;
    return real(c, column, lo, hi, lo_open);
  }
  std::string text(int c, const char* column) const {
    if (sqlite3_column_type(q_, c) != SQLITE_TEXT) bad(c, column, "TEXT");
    return reinterpret_cast<const char*>(sqlite3_column_text(q_, c));
  }

 private:
  std::string shown(int c) const {
    switch (sqlite3_column_type(q_, c)) {
      case SQLITE_NULL: return "NULL";
      case SQLITE_INTEGER: return std::to_string(sqlite3_column_int64(q_, c));
      case SQLITE_FLOAT: return g(sqlite3_column_double(q_, c));
      case SQLITE_TEXT: {
        std::string t = reinterpret_cast<const char*>(sqlite3_column_text(q_, c));
        if (t.size() > 40) t = t.substr(0, 40) + "...";
        return "'" + t + "' (TEXT)";
      }
      default: return "a BLOB of " + std::to_string(sqlite3_column_bytes(q_, c)) + " bytes";
    }
  }
  sqlite3_stmt* q_;
  const std::string& path_;
  std::string student_;
  const char* table_;
};

}  // namespace

StoreLimits StoreLimits::from_config(const CoachConfig& cfg) noexcept {
  StoreLimits l;
  l.cps_m = cfg.cps.cps_m;
  l.kd = cfg.gains.kd;
  return l;
}

struct CoachStore::Statements {
  Stmt begin, commit, rollback;
  Stmt insert_practice, update_student, upsert_progress, update_session, end_session;
  Stmt sync_full, sync_normal, insert_loss, prune, raise_horizon, known, journal;
};

const char* CoachStore::migration_sql(int v) noexcept {
  if (v < 1 || v > kSchemaVersion) return nullptr;
  return kMigrations[static_cast<std::size_t>(v)];
}

void CoachStore::fail(const std::string& what) const {
  throw StoreError(path_ + ": " + what + ": " + errmsg(db_));
}

void CoachStore::exec(const char* sql) const {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql, nullptr, nullptr, &err) != SQLITE_OK) {
    std::string msg = err ? err : errmsg(db_);
    sqlite3_free(err);
    throw StoreError(path_ + ": " + msg);
  }
}

namespace {
// Steps `s` and resets it; the first failure sets `status` naming `what` and SQLite's reason.
bool step_checked(const Stmt& s, int want, const char* what, sqlite3* db, const std::string& path,
                  StoreStatus& status) noexcept {
  const int rc = s.step();
  s.reset();
  if (rc != want && status.ok) {
    status.ok = false;
    status.error = path + ": " + what + ": " + errmsg(db);
  }
  return status.ok;
}

// First column of the first row as text ("" when no row); throws with the reason.
std::string query_text(sqlite3* db, const std::string& path, const char* sql) {
  sqlite3_stmt* s = nullptr;
  if (sqlite3_prepare_v2(db, sql, -1, &s, nullptr) != SQLITE_OK) {
    const std::string e = errmsg(db);
    sqlite3_finalize(s);
    throw StoreError(path + ": " + e);
  }
  std::string out;
  const int rc = sqlite3_step(s);
  if (rc == SQLITE_ROW) {
    const unsigned char* t = sqlite3_column_text(s, 0);
    out = t ? reinterpret_cast<const char*>(t) : "";
  } else if (rc != SQLITE_DONE) {
    const std::string e = errmsg(db);
    sqlite3_finalize(s);
    throw StoreError(path + ": " + e);
  }
  sqlite3_finalize(s);
  return out;
}
}  // namespace

CoachStore::CoachStore(const std::string& path, Options options) : path_(path) {
  struct stat sb {};
  const bool existed = ::stat(path.c_str(), &sb) == 0;
  if (!existed && !options.create) {
    throw StoreError(path + ": no such student database");
  }
  int flags = SQLITE_OPEN_READWRITE | SQLITE_OPEN_NOMUTEX;
  if (options.create) flags |= SQLITE_OPEN_CREATE;
  if (sqlite3_open_v2(path.c_str(), &db_, flags, nullptr) != SQLITE_OK) {
    const std::string e = errmsg(db_);
    sqlite3_close(db_);
    db_ = nullptr;
    throw StoreError(path + ": cannot open the student database: " + e);
  }
  try {
    sqlite3_extended_result_codes(db_, 1);
    sqlite3_busy_timeout(db_, 5000);  // a `dtr-coach students` reader may hold a lock briefly
    // Reading the header fails here for a file that is not an SQLite database.
    int app = 0, version = 0;
    try {
      app = std::stoi(query_text(db_, path_, "PRAGMA application_id"));
      version = std::stoi(query_text(db_, path_, "PRAGMA user_version"));
    } catch (const StoreError& e) {
      throw StoreError(std::string(e.what()) +
                       "; the file is damaged or not a student database, refusing to use it "
                       "(restore a backup or pass another --db)");
    }
    const std::string tables =
        query_text(db_, path_, "SELECT count(*) FROM sqlite_schema");
    const bool empty = app == 0 && version == 0 && tables == "0";
    if (!empty && app != kApplicationId) {
      std::ostringstream s;
      s << path_ << ": not a dtr-coach student database (application_id " << app
        << ", expected " << kApplicationId << "); refusing to use it";
      throw StoreError(s.str());
    }
    if (version > kSchemaVersion) {
      throw StoreError(path_ + ": written by a newer dtr-coach (schema version " +
                       std::to_string(version) + "; this build knows up to " +
                       std::to_string(kSchemaVersion) +
                       "); refusing to open it: upgrade dtr-coach or pass another --db");
    }
    if (!empty) {
      const std::string check = query_text(db_, path_, "PRAGMA quick_check");
      if (check != "ok") {
        throw StoreError(path_ + ": the student database is damaged (quick_check: " + check +
                         "); refusing to use it (restore a backup or pass another --db)");
      }
    }
    // WAL: readers do not block the writer; synchronous=FULL: every commit is fsync'ed, so
    // a practice that was reported stored survives a power cut too, not only a kill -9
    // (NORMAL would keep the file consistent but may lose the last commits on power loss;
    // at one commit per figure, every few seconds, FULL costs nothing that matters).
    const std::string mode = query_text(db_, path_, "PRAGMA journal_mode=WAL");
    if (mode != "wal") {
      throw StoreError(path_ + ": cannot switch the student database to WAL (journal_mode " +
                       mode + ")");
    }
    exec("PRAGMA synchronous=FULL");  // NORMAL only around a journal write
    exec("PRAGMA foreign_keys=ON");
    if (version < kSchemaVersion) migrate(version);

    st_ = std::make_unique<Statements>();
    st_->begin = Stmt(db_, "BEGIN IMMEDIATE");
    st_->commit = Stmt(db_, "COMMIT");
    st_->rollback = Stmt(db_, "ROLLBACK");
    st_->insert_practice = Stmt(db_,
        "INSERT INTO practices(student_id, session_id, practice, figure, n, error, samples, "
        "l1, l2, l3, l4, zone, z, cps, cps_raw, colour, gamma_star, gamma, kd_x, kd_y, kd_phi, "
        "kf, accuracy, stamp_ns, n_effective, forgiveness, event_source, figure_index, missed) "
        "VALUES(?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)");
    st_->update_student = Stmt(db_,
        "UPDATE students SET practices = ?, cps = ?, cps_raw = ?, cps_sum = ?, "
        "last_practice_ns = ? WHERE id = ?");
    st_->upsert_progress = Stmt(db_,
        "INSERT INTO figure_progress(student_id, figure, practices, effective) "
        "VALUES(?,?,?,?) ON CONFLICT(student_id, figure) DO UPDATE SET "
        "practices = excluded.practices, effective = excluded.effective");
    st_->update_session = Stmt(db_,
        "UPDATE sessions SET n_blue = ?, n_green = ?, n_yellow = ?, n_orange = ?, n_grey = ?, "
        "accuracy = ? WHERE id = ?");
    st_->end_session = Stmt(db_, "UPDATE sessions SET ended_ns = ? WHERE id = ?");
    st_->sync_full = Stmt(db_, "PRAGMA synchronous=FULL");
    st_->sync_normal = Stmt(db_, "PRAGMA synchronous=NORMAL");
    st_->insert_loss = Stmt(db_,
        "INSERT INTO figure_losses(student_id, session_id, event_source, stamp_ns, figure, "
        "figure_index, start_ns, samples, reason, recorded_ns) VALUES(?,?,?,?,?,?,?,?,?,?)");
    st_->prune = Stmt(db_,
        "DELETE FROM inbox WHERE student_id = ?1 AND stamp_ns < ?2 AND id != coalesce("
        "(SELECT max(id) FROM inbox WHERE student_id = ?1 AND kind = 0), -1)");
    st_->raise_horizon = Stmt(db_,
        "INSERT INTO handled(id, horizon_ns) VALUES(1, ?1) ON CONFLICT(id) DO UPDATE SET "
        "horizon_ns = max(horizon_ns, excluded.horizon_ns)");
    st_->known = Stmt(db_,
        "SELECT (SELECT count(*) FROM practices WHERE event_source = ?1 AND stamp_ns = ?2) + "
        "(SELECT count(*) FROM figure_losses WHERE event_source = ?1 AND stamp_ns = ?2)");
    st_->journal = Stmt(db_,
        "INSERT INTO inbox(student_id, kind, stamp_ns, payload) VALUES(?,?,?,?)");
  } catch (...) {
    st_.reset();
    sqlite3_close(db_);
    db_ = nullptr;
    throw;
  }
}

CoachStore::~CoachStore() {
  st_.reset();  // statements before the connection
  sqlite3_close(db_);
}

void CoachStore::migrate(int from) {
  // One transaction for all steps: a crash mid-migration leaves the old version intact.
  exec("BEGIN IMMEDIATE");
  try {
    for (int v = from + 1; v <= kSchemaVersion; ++v) {
      exec(kMigrations[static_cast<std::size_t>(v)]);
    }
    exec(("PRAGMA application_id=" + std::to_string(kApplicationId)).c_str());
    exec(("PRAGMA user_version=" + std::to_string(kSchemaVersion)).c_str());
    exec("COMMIT");
  } catch (const StoreError& e) {
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    throw StoreError(std::string(e.what()) + " (migrating from schema version " +
                     std::to_string(from) + ")");
  }
}

int CoachStore::schema_version() const {
  return std::stoi(query_text(db_, path_, "PRAGMA user_version"));
}

StudentRecord CoachStore::load_student(std::int64_t id) const {
  StudentRecord r{};
  Stmt s(db_,
         "SELECT id, name, created_ns, practices, cps, cps_raw, cps_sum, last_practice_ns, "
         "baseline_kd_x, baseline_kd_y, baseline_kd_phi, baseline_kf, "
         "(SELECT count(*) FROM sessions WHERE student_id = students.id), "
         "(SELECT accuracy FROM sessions WHERE student_id = students.id AND "
         "  (n_blue + n_green + n_yellow + n_orange + n_grey) > 0 ORDER BY id DESC LIMIT 1) "
         "FROM students WHERE id = ?");
  s.bind(1, id);
  if (s.step() != SQLITE_ROW) fail("no student with id " + std::to_string(id));
  sqlite3_stmt* q = s.get();
  // Every value is checked before it is used (issue 18 item 5): a damaged or hand-edited row
  // is refused with the student, table, column, value and allowed range.
  RowCheck c(q, path_, "id " + std::to_string(id), "students");
  r.id = sqlite3_column_int64(q, 0);
  r.name = c.text(1, "name");
  c.set_student(r.name);
  r.created_ns = c.integer(2, "created_ns", 0, kI64Max);
  const std::int64_t practices = c.integer(3, "practices", 0, std::int64_t{1} << 40);
  r.state.practices = static_cast<std::uint64_t>(practices);
  r.state.cps.cps = c.real(4, "cps", -limits_.cps_m, limits_.cps_m);
  r.state.cps.raw = c.real(5, "cps_raw", -kInf, kInf);
  // Each CPS_k is in [-cps_m, cps_m], so their sum is within practices x cps_m.
  const double sum_bound = limits_.cps_m * static_cast<double>(practices);
  r.state.cps_sum = c.real(6, "cps_sum", -sum_bound, sum_bound, false, 1e-9 * (sum_bound + 1.0));
  const auto last = c.opt_integer(7, "last_practice_ns", 0, kI64Max);
  r.state.has_last_practice = last.has_value();
  r.state.last_practice_ns = last.value_or(0);
  const int null_baseline = c.null(8) + c.null(9) + c.null(10) + c.null(11);
  if (null_baseline != 0 && null_baseline != 4) {
    for (int k = 8; k <= 11; ++k) {
      if (c.null(k)) {
        c.bad(k, k == 8 ? "baseline_kd_x" : k == 9 ? "baseline_kd_y" : k == 10 ? "baseline_kd_phi" : "baseline_kf",
              "all four baseline gains set, or none");
      }
    }
  }
  if (null_baseline == 0) {
    r.baseline = Gains{{c.real(8, "baseline_kd_x", 0.0, kInf, true),
                        c.real(9, "baseline_kd_y", 0.0, kInf, true),
                        c.real(10, "baseline_kd_phi", 0.0, kInf, true)},
                       c.real(11, "baseline_kf", 0.0, 1.0)};
  }
  r.sessions = sqlite3_column_int64(q, 12);
  {
    RowCheck sc(q, path_, r.name, "sessions");
    r.last_accuracy = sc.opt_real(13, "accuracy", 0.0, 1.0);
  }

  Stmt f(db_, "SELECT figure, practices, effective FROM figure_progress WHERE student_id = ?");
  f.bind(1, id);
  RowCheck fc(f.get(), path_, r.name, "figure_progress");
  int rc;
  std::uint64_t figure_sum = 0;
  while ((rc = f.step()) == SQLITE_ROW) {
    const std::string name = fc.text(0, "figure");
    const auto fig = parse_figure(name);
    if (!fig) fc.bad(0, "figure", "forward, backward, cclf, cclb, ccrf, ccrb");
    FigureProgress& p = r.state.figures[figure_index(*fig)];
    const std::int64_t n = fc.integer(1, "practices", 0, practices);
    p.practices = static_cast<std::uint32_t>(n);
    figure_sum += static_cast<std::uint64_t>(n);
    // Forgiveness only lowers it, each practice adds 1: never above the practice count.
    p.effective = fc.real(2, "effective", 0.0, static_cast<double>(n), false, 1e-9);
  }
  if (rc != SQLITE_DONE) fail("reading figure_progress");
  if (figure_sum != r.state.practices) {
    throw StoreError(path_ + ": student '" + r.name + "': figure_progress.practices sum to " +
                     std::to_string(figure_sum) + " but students.practices = " +
                     std::to_string(r.state.practices) +
                     "; refusing to use this student's record (repair the rows or restore a "
                     "backup of the database)");
  }
  return r;
}

std::optional<StudentRecord> CoachStore::find_student(const std::string& name) const {
  Stmt s(db_, "SELECT id FROM students WHERE name = ?");
  s.bind(1, name.c_str());
  const int rc = s.step();
  if (rc == SQLITE_DONE) return std::nullopt;
  if (rc != SQLITE_ROW) fail("looking up student '" + name + "'");
  return load_student(sqlite3_column_int64(s.get(), 0));
}

StudentRecord CoachStore::open_student(const std::string& name, std::int64_t now_ns) {
  if (name.empty()) throw StoreError(path_ + ": a student needs a non-empty name");
  if (auto r = find_student(name)) return *r;
  Stmt s(db_, "INSERT INTO students(name, created_ns) VALUES(?, ?)");
  s.bind(1, name.c_str());
  s.bind(2, now_ns);
  if (s.step() != SQLITE_DONE) fail("adding student '" + name + "'");
  return load_student(sqlite3_last_insert_rowid(db_));
}

std::vector<StudentRecord> CoachStore::students() const {
  std::vector<std::int64_t> ids;
  Stmt s(db_, "SELECT id FROM students ORDER BY name");
  int rc;
  while ((rc = s.step()) == SQLITE_ROW) ids.push_back(sqlite3_column_int64(s.get(), 0));
  if (rc != SQLITE_DONE) fail("listing students");
  std::vector<StudentRecord> out;
  for (auto id : ids) out.push_back(load_student(id));
  return out;
}

void CoachStore::set_baseline(std::int64_t student_id, const Gains& g) {
  Stmt s(db_,
         "UPDATE students SET baseline_kd_x = ?, baseline_kd_y = ?, baseline_kd_phi = ?, "
         "baseline_kf = ? WHERE id = ?");
  s.bind(1, g.kd[0]);
  s.bind(2, g.kd[1]);
  s.bind(3, g.kd[2]);
  s.bind(4, g.kf);
  s.bind(5, student_id);
  if (s.step() != SQLITE_DONE) fail("setting the baseline gains");
}

std::int64_t CoachStore::begin_session(std::int64_t student_id, std::int64_t t_ns,
                                       CoachMode mode) {
  Stmt s(db_, "INSERT INTO sessions(student_id, started_ns, mode) VALUES(?, ?, ?)");
  s.bind(1, student_id);
  s.bind(2, t_ns);
  s.bind(3, mode_name(mode));
  if (s.step() != SQLITE_DONE) fail("starting a session");
  return sqlite3_last_insert_rowid(db_);
}

StoreStatus CoachStore::begin_figure_transaction(const char* what, const FigureEndId* end) noexcept {
  StoreStatus status{};
  if (!step_checked(st_->sync_full, SQLITE_DONE, "setting synchronous=FULL", db_, path_, status)) return status;
  if (!step_checked(st_->begin, SQLITE_DONE, what, db_, path_, status)) return status;
  if (end && figure_end_known(end->source.c_str(), end->stamp_ns)) {
    st_->rollback.step();
    st_->rollback.reset();
    return {false, path_ + ": figure end " + end->source + "@" + std::to_string(end->stamp_ns) +
                       " is stored already (as a practice or a loss); not stored again"};
  }
  return status;
}

StoreStatus CoachStore::record_practice(std::int64_t student_id, std::int64_t session_id,
                                        const PracticeResult& r, const StudentState& after,
                                        const SessionStats& session,
                                        const FigureEndId* end) noexcept {
  StoreStatus status{};
  auto check = [&](const Stmt& s, int want, const char* what) {
    return step_checked(s, want, what, db_, path_, status);
  };
  status = begin_figure_transaction("beginning the practice transaction", end);
  if (!status.ok) return status;

  const Stmt& p = st_->insert_practice;
  int i = 1;
  p.bind(i++, student_id);
  p.bind(i++, session_id);
  p.bind(i++, i64(r.practice));
  p.bind(i++, figure_name(r.figure));
  p.bind(i++, static_cast<std::int64_t>(r.n));
  p.bind(i++, r.error);
  p.bind(i++, i64(r.samples));
  for (double l : r.limits.upper) p.bind(i++, l);
  p.bind(i++, zone_name(r.zone));
  p.bind(i++, r.z);
  p.bind(i++, r.cps);
  p.bind(i++, r.cps_raw);
  p.bind(i++, zone_name(r.colour));
  p.bind(i++, r.gamma_star);
  p.bind(i++, r.gamma);
  for (double k : r.gains.kd) p.bind(i++, k);
  p.bind(i++, r.gains.kf);
  p.bind(i++, r.accuracy);
  p.bind(i++, r.stamp_ns);
  p.bind(i++, r.n_effective);
  p.bind(i++, r.forgiveness);
  if (end) {
    p.bind(i++, end->source.c_str());
    p.bind(i++, end->figure_index);
  } else {
    p.bind_null(i++);
    p.bind_null(i++);
  }
  p.bind(i++, i64(r.missed));
  bool ok = check(p, SQLITE_DONE, "storing the practice");
  if (ok && end) {
    st_->prune.bind(1, student_id);
    st_->prune.bind(2, end->stamp_ns);
    ok = check(st_->prune, SQLITE_DONE, "dropping the inbox rows of the practice");
  }

  if (ok) {
    const Stmt& s = st_->update_student;
    s.bind(1, i64(after.practices));
    s.bind(2, after.cps.cps);
    s.bind(3, after.cps.raw);
    s.bind(4, after.cps_sum);
    if (after.has_last_practice) {
      s.bind(5, after.last_practice_ns);
    } else {
      s.bind_null(5);
    }
    s.bind(6, student_id);
    ok = check(s, SQLITE_DONE, "updating the student");
  }
  for (std::size_t f = 0; ok && f < kFigureCount; ++f) {
    const FigureProgress& fp = after.figures[f];
    if (fp.practices == 0 && fp.effective == 0.0) continue;
    const Stmt& s = st_->upsert_progress;
    s.bind(1, student_id);
    s.bind(2, figure_name(static_cast<Figure>(f)));
    s.bind(3, static_cast<std::int64_t>(fp.practices));
    s.bind(4, fp.effective);
    ok = check(s, SQLITE_DONE, "updating the figure counts");
  }
  if (ok) {
    const Stmt& s = st_->update_session;
    for (std::size_t z = 0; z < kZoneCount; ++z) {
      s.bind(static_cast<int>(z) + 1, i64(session.zone_counts[z]));
    }
    s.bind(6, r.accuracy);
    s.bind(7, session_id);
    ok = check(s, SQLITE_DONE, "updating the session");
  }
  if (ok) ok = check(st_->commit, SQLITE_DONE, "committing the practice");
  if (!ok) {
    st_->rollback.step();
    st_->rollback.reset();
  }
  return status;
}

StoreStatus CoachStore::end_session(std::int64_t session_id, std::int64_t t_ns) noexcept {
  const Stmt& s = st_->end_session;
  s.bind(1, t_ns);
  s.bind(2, session_id);
  const int rc = s.step();
  s.reset();
  if (rc != SQLITE_DONE) return {false, path_ + ": ending the session: " + errmsg(db_)};
  return {};
}

StoreStatus CoachStore::set_sync(bool full) noexcept {
  const Stmt& s = full ? st_->sync_full : st_->sync_normal;
  const int rc = s.step();
  s.reset();
  if (rc != SQLITE_DONE) return {false, path_ + ": setting synchronous: " + errmsg(db_)};
  return {};
}

StoreStatus CoachStore::record_loss(const FigureLoss& l, std::int64_t now_ns) noexcept {
  StoreStatus status{};
  auto check = [&](const Stmt& s, int want, const char* what) {
    return step_checked(s, want, what, db_, path_, status);
  };
  status = begin_figure_transaction("beginning the loss transaction", &l.id);
  if (!status.ok) return status;
  const Stmt& s = st_->insert_loss;
  s.bind(1, l.student_id);
  s.bind(2, l.session_id);
  s.bind(3, l.id.source.c_str());
  s.bind(4, l.id.stamp_ns);
  s.bind(5, static_cast<std::int64_t>(l.figure));
  s.bind(6, l.id.figure_index);
  if (l.has_start) {
    s.bind(7, l.start_ns);
  } else {
    s.bind_null(7);
  }
  s.bind(8, i64(l.samples));
  s.bind(9, l.reason.c_str());
  s.bind(10, now_ns);
  bool ok = check(s, SQLITE_DONE, "storing the figure loss");
  if (ok) {
    st_->prune.bind(1, l.student_id);
    st_->prune.bind(2, l.id.stamp_ns);
    ok = check(st_->prune, SQLITE_DONE, "dropping the inbox rows of the lost figure");
  }
  if (ok) ok = check(st_->commit, SQLITE_DONE, "committing the figure loss");
  if (!ok) {
    st_->rollback.step();
    st_->rollback.reset();
  }
  return status;
}

bool CoachStore::figure_end_known(const char* source, std::int64_t stamp_ns) noexcept {
  const Stmt& s = st_->known;
  s.bind(1, source);
  s.bind(2, stamp_ns);
  bool known = false;
  if (s.step() == SQLITE_ROW) known = sqlite3_column_int64(s.get(), 0) > 0;
  s.reset();
  return known;
}

std::int64_t CoachStore::horizon_ns() const {
  const std::string v = query_text(db_, path_,
      "SELECT max(coalesce((SELECT max(stamp_ns) FROM practices WHERE event_source IS NOT NULL), "
      "-9223372036854775808), coalesce((SELECT max(stamp_ns) FROM figure_losses), "
      "-9223372036854775808), coalesce((SELECT horizon_ns FROM handled WHERE id = 1), "
      "-9223372036854775808))");
  return std::stoll(v);
}

std::vector<FigureLoss> CoachStore::losses() const {
  Stmt s(db_,
         "SELECT student_id, session_id, event_source, stamp_ns, figure, figure_index, start_ns, "
         "samples, reason FROM figure_losses ORDER BY stamp_ns, id");
  std::vector<FigureLoss> out;
  int rc;
  while ((rc = s.step()) == SQLITE_ROW) {
    sqlite3_stmt* q = s.get();
    FigureLoss l;
    l.student_id = sqlite3_column_int64(q, 0);
    l.session_id = sqlite3_column_int64(q, 1);
    const unsigned char* src = sqlite3_column_text(q, 2);
    l.id.source = src ? reinterpret_cast<const char*>(src) : "";
    l.id.stamp_ns = sqlite3_column_int64(q, 3);
    l.figure = sqlite3_column_int(q, 4);
    l.id.figure_index = sqlite3_column_int64(q, 5);
    l.has_start = sqlite3_column_type(q, 6) != SQLITE_NULL;
    l.start_ns = sqlite3_column_int64(q, 6);
    l.samples = static_cast<std::uint64_t>(sqlite3_column_int64(q, 7));
    const unsigned char* why = sqlite3_column_text(q, 8);
    l.reason = why ? reinterpret_cast<const char*>(why) : "";
    out.push_back(std::move(l));
  }
  if (rc != SQLITE_DONE) fail("reading figure_losses");
  return out;
}

StoreStatus CoachStore::journal(std::int64_t student_id, int kind, std::int64_t stamp_ns,
                                const std::uint8_t* payload, std::size_t size) noexcept {
  // synchronous=NORMAL: the row is in the WAL (the kernel's page cache) when this returns,
  // which a kill of the process does not lose; no fsync per couple state (100 Hz).
  if (StoreStatus st = set_sync(false); !st.ok) return st;
  const Stmt& s = st_->journal;
  s.bind(1, student_id);
  s.bind(2, static_cast<std::int64_t>(kind));
  s.bind(3, stamp_ns);
  s.bind_blob(4, payload, size);
  const int rc = s.step();
  s.reset();
  StoreStatus out{};
  if (rc != SQLITE_DONE) out = {false, path_ + ": journaling an input: " + errmsg(db_)};
  if (StoreStatus st = set_sync(true); !st.ok && out.ok) out = st;
  return out;
}

std::vector<InboxRow> CoachStore::inbox(std::int64_t student_id) const {
  Stmt s(db_, "SELECT id, kind, stamp_ns, payload FROM inbox WHERE student_id = ? ORDER BY id");
  s.bind(1, student_id);
  std::vector<InboxRow> out;
  int rc;
  while ((rc = s.step()) == SQLITE_ROW) {
    sqlite3_stmt* q = s.get();
    InboxRow r;
    r.id = sqlite3_column_int64(q, 0);
    r.kind = sqlite3_column_int(q, 1);
    r.stamp_ns = sqlite3_column_int64(q, 2);
    const auto* b = static_cast<const std::uint8_t*>(sqlite3_column_blob(q, 3));
    r.payload.assign(b, b + sqlite3_column_bytes(q, 3));
    out.push_back(std::move(r));
  }
  if (rc != SQLITE_DONE) fail("reading the inbox");
  return out;
}

StoreStatus CoachStore::prune_inbox(std::int64_t student_id, std::int64_t before_ns) noexcept {
  if (StoreStatus st = set_sync(false); !st.ok) return st;
  StoreStatus out{};
  st_->prune.bind(1, student_id);
  st_->prune.bind(2, before_ns);
  int rc = st_->prune.step();
  st_->prune.reset();
  if (rc == SQLITE_DONE) {
    st_->raise_horizon.bind(1, before_ns);
    rc = st_->raise_horizon.step();
    st_->raise_horizon.reset();
  }
  if (rc != SQLITE_DONE) out = {false, path_ + ": pruning the inbox: " + errmsg(db_)};
  if (StoreStatus st = set_sync(true); !st.ok && out.ok) out = st;
  return out;
}

std::string CoachStore::integrity_check() const {
  return query_text(db_, path_, "PRAGMA integrity_check");
}

std::int64_t CoachStore::practice_count() const {
  return std::stoll(query_text(db_, path_, "SELECT count(*) FROM practices"));
}

std::vector<StoredPractice> CoachStore::practices(std::int64_t student_id) const {
  Stmt s(db_,
         "SELECT p.session_id, p.practice, p.figure, p.n, p.n_effective, p.forgiveness, p.error, "
         "p.samples, p.l1, p.l2, p.l3, p.l4, p.zone, p.z, p.cps, p.cps_raw, p.colour, "
         "p.gamma_star, p.gamma, p.kd_x, p.kd_y, p.kd_phi, p.kf, p.accuracy, p.stamp_ns, "
         "x.mode, (SELECT name FROM students WHERE id = p.student_id), p.missed "
         "FROM practices p JOIN sessions x ON x.id = p.session_id WHERE p.student_id = ? "
         "ORDER BY p.practice");
  s.bind(1, student_id);
  std::vector<StoredPractice> out;
  int rc;
  RowCheck c(s.get(), path_, "id " + std::to_string(student_id), "practices");
  const char* kd_names[3] = {"kd_x", "kd_y", "kd_phi"};
  while ((rc = s.step()) == SQLITE_ROW) {
    sqlite3_stmt* q = s.get();
    if (sqlite3_column_type(q, 26) == SQLITE_TEXT) {
      c.set_student(reinterpret_cast<const char*>(sqlite3_column_text(q, 26)));
    }
    StoredPractice sp{};
    PracticeResult& r = sp.result;
    sp.session_id = sqlite3_column_int64(q, 0);
    r.practice = static_cast<std::uint64_t>(c.integer(1, "practice", 1, std::int64_t{1} << 40));
    const auto fig = parse_figure(c.text(2, "figure"));
    if (!fig) c.bad(2, "figure", "forward, backward, cclf, cclb, ccrf, ccrb");
    const auto zone = parse_zone(c.text(12, "zone"));
    if (!zone) c.bad(12, "zone", "blue, green, yellow, orange, grey");
    const auto colour = parse_zone(c.text(16, "colour"));
    if (!colour) c.bad(16, "colour", "blue, green, yellow, orange, grey");
    r.figure = *fig;
    const std::int64_t n = c.integer(3, "n", 0, std::numeric_limits<std::uint32_t>::max());
    r.n = static_cast<std::uint32_t>(n);
    r.n_effective = c.real(4, "n_effective", 0.0, static_cast<double>(n), false, 1e-9);
    r.forgiveness = c.real(5, "forgiveness", 0.0, 1.0, true);
    r.error = c.real(6, "error", 0.0, kInf);
    r.samples = static_cast<std::uint64_t>(c.integer(7, "samples", 0, kI64Max));
    const char* l_names[4] = {"l1", "l2", "l3", "l4"};
    for (int i = 0; i < 4; ++i) {
      r.limits.upper[static_cast<std::size_t>(i)] = c.real(8 + i, l_names[i], 0.0, kInf, true);
    }
    r.zone = *zone;
    r.z = c.real(13, "z", -kInf, kInf);
    r.cps = c.real(14, "cps", -limits_.cps_m, limits_.cps_m);
    r.cps_raw = c.real(15, "cps_raw", -kInf, kInf);
    r.colour = *colour;
    r.gamma_star = c.real(17, "gamma_star", -1.0, 1.0);
    r.gamma = c.real(18, "gamma", 0.0, 1.0);
    // PT gains come from eq. 14 within [kd_min, kd_max]; constant ones are the baseline (> 0).
    const bool pt = sqlite3_column_type(q, 25) == SQLITE_TEXT &&
                    std::string(reinterpret_cast<const char*>(sqlite3_column_text(q, 25))) == "pt";
    for (int i = 0; i < 3; ++i) {
      const KdRange& k = limits_.kd[static_cast<std::size_t>(i)];
      r.gains.kd[static_cast<std::size_t>(i)] =
          pt ? c.real(19 + i, kd_names[i], k.min, k.max, false, 1e-9 * k.max) : c.real(19 + i, kd_names[i], 0.0, kInf, true);
    }
    r.gains.kf = c.real(22, "kf", 0.0, 1.0);
    r.accuracy = c.real(23, "accuracy", 0.0, 1.0);
    r.stamp_ns = c.integer(24, "stamp_ns", std::numeric_limits<std::int64_t>::min(), kI64Max);
    r.missed = static_cast<std::uint64_t>(c.integer(27, "missed", 0, kI64Max));
    out.push_back(sp);
  }
  if (rc != SQLITE_DONE) fail("reading practices");
  return out;
}

std::vector<std::string> CoachStore::verify() const {
  std::vector<std::string> problems;
  auto collect = [&](const char* sql, const char* what) {
    Stmt s(db_, sql);
    int rc;
    while ((rc = s.step()) == SQLITE_ROW) {
      const unsigned char* t = sqlite3_column_text(s.get(), 0);
      problems.push_back(std::string(what) + ": " + (t ? reinterpret_cast<const char*>(t) : ""));
    }
    if (rc != SQLITE_DONE) fail(std::string("checking ") + what);
  };
  collect(
      "SELECT s.name || ' has practices = ' || s.practices || ' but ' || "
      "(SELECT count(*) FROM practices p WHERE p.student_id = s.id) || ' practice rows' "
      "FROM students s WHERE s.practices != "
      "(SELECT count(*) FROM practices p WHERE p.student_id = s.id)",
      "student practice count");
  collect(
      "SELECT s.name || ' per-figure counts sum to ' || "
      "(SELECT coalesce(sum(f.practices), 0) FROM figure_progress f WHERE f.student_id = s.id) "
      "|| ', expected ' || s.practices FROM students s WHERE s.practices != "
      "(SELECT coalesce(sum(f.practices), 0) FROM figure_progress f WHERE f.student_id = s.id)",
      "figure counts");
  collect(
      "SELECT s.name || ' figure ' || f.figure || ': ' || f.practices || ' practices, ' || "
      "(SELECT count(*) FROM practices p WHERE p.student_id = s.id AND p.figure = f.figure) || "
      "' rows' FROM students s JOIN figure_progress f ON f.student_id = s.id WHERE f.practices "
      "!= (SELECT count(*) FROM practices p WHERE p.student_id = s.id AND p.figure = f.figure)",
      "figure rows");
  collect(
      "SELECT s.name || ' CPS ' || s.cps || ' differs from its last practice' FROM students s "
      "JOIN practices p ON p.student_id = s.id AND p.practice = s.practices WHERE p.cps != s.cps",
      "student CPS");
  collect(
      "SELECT s.name || ' practice numbers are not 1..' || s.practices FROM students s WHERE "
      "s.practices > 0 AND (SELECT max(practice) FROM practices p WHERE p.student_id = s.id) "
      "!= s.practices",
      "practice numbering");
  collect(
      "SELECT 'session ' || x.id || ' zone counts sum to ' || "
      "(x.n_blue + x.n_green + x.n_yellow + x.n_orange + x.n_grey) || ' but it has ' || "
      "(SELECT count(*) FROM practices p WHERE p.session_id = x.id) || ' practices' "
      "FROM sessions x WHERE (x.n_blue + x.n_green + x.n_yellow + x.n_orange + x.n_grey) != "
      "(SELECT count(*) FROM practices p WHERE p.session_id = x.id)",
      "session counts");
  return problems;
}

}  // namespace dtr::coach
