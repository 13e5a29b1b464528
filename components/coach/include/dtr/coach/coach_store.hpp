#pragma once
// Persistent student history in an embedded SQLite database: students, sessions and every
// scored practice. WAL journal; each practice is one synchronous=FULL transaction that is on
// disk when record_practice() returns, so a kill -9 (or a power cut) loses at most the
// practice in flight. A practice from a figure end is keyed by the end's identity (writer,
// stamp): the same figure end is stored once, whatever redelivers it. `dtr-coach run` also
// journals every input it takes (the inbox, synchronous=NORMAL: survives a kill of the
// process) so that a restart rebuilds the figure in progress (docs/coach.md, "No practice
// lost"). A damaged database, a foreign one, or one written by a newer schema is refused with
// a message naming the file; it is never reset. Every value read back is range-checked
// (set_limits) and a bad one refused with the student, table, column, value and range.
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dtr/coach/coach_config.hpp"
#include "dtr/coach/practice_result.hpp"
#include "dtr/coach/session_stats.hpp"
#include "dtr/coach/store_error.hpp"
#include "dtr/coach/stored_practice.hpp"
#include "dtr/coach/student_record.hpp"

struct sqlite3;
struct sqlite3_stmt;

namespace dtr::coach {

// Result of a write after set-up: no exception, the reason in `error`.
struct StoreStatus {
  bool ok = true;
  std::string error;
};

// The identity of a figure end (FigureEvent FIGURE_END): the writer's name and the sample
// stamp of the end. A redelivered copy has the same identity; two figure ends of one
// controller never have the same stamp.
struct FigureEndId {
  std::string source;            // header.source ("" for a writer that does not fill it)
  std::int64_t stamp_ns = 0;     // header.stamp_ns
  std::int64_t figure_index = 0; // position in the lesson plan (stored, not part of the key)
};

// A figure end that was received but not scored (table figure_losses).
struct FigureLoss {
  std::int64_t student_id = 0;
  std::int64_t session_id = 0;
  FigureEndId id;
  int figure = 0;                 // the IDL code (msg::Figure), whatever it was
  bool has_start = false;
  std::int64_t start_ns = 0;      // the figure start the coach had, if any
  std::uint64_t samples = 0;      // couple states the coach had averaged
  std::string reason;
};

// One journaled input of `dtr-coach run` (table inbox): kind 0 = couple state, 1 = figure
// event; payload = the CDR of the sample.
struct InboxRow {
  std::int64_t id = 0;
  int kind = 0;
  std::int64_t stamp_ns = 0;
  std::vector<std::uint8_t> payload;
};

// What a value read back from the database must satisfy (the configuration's ranges). The
// defaults check types, finiteness and the ranges that do not depend on the configuration.
struct StoreLimits {
  double cps_m = 1e300;  // |CPS| <= cps_m
  std::array<KdRange, kGainAxes> kd{{{0.0, 1e300}, {0.0, 1e300}, {0.0, 1e300}}};
  static StoreLimits from_config(const CoachConfig& cfg) noexcept;
};

class CoachStore {
 public:
  static constexpr int kSchemaVersion = 3;
  static constexpr std::int32_t kApplicationId = 0x44545243;  // "DTRC"

  struct Options {
    bool create = true;  // false: a missing file is an error
  };

  // Opens (creating and migrating as needed). Throws StoreError "PATH: ..." when the file
  // cannot be opened, is not an SQLite database, fails PRAGMA quick_check, belongs to
  // another application, or has a schema newer than kSchemaVersion.
  explicit CoachStore(const std::string& path, Options options);
  explicit CoachStore(const std::string& path) : CoachStore(path, Options{}) {}
  ~CoachStore();
  CoachStore(const CoachStore&) = delete;
  CoachStore& operator=(const CoachStore&) = delete;

  // The SQL that takes a database from version v - 1 to v (1 <= v <= kSchemaVersion), for
  // tests that build an old database; nullptr outside that range.
  static const char* migration_sql(int v) noexcept;

  const std::string& path() const noexcept { return path_; }
  // Ranges every value read back must satisfy (default: StoreLimits{}).
  void set_limits(const StoreLimits& limits) noexcept { limits_ = limits; }
  int schema_version() const;

  // Set-up (throw StoreError on failure).
  StudentRecord open_student(const std::string& name, std::int64_t now_ns);
  std::optional<StudentRecord> find_student(const std::string& name) const;
  std::vector<StudentRecord> students() const;
  void set_baseline(std::int64_t student_id, const Gains& gains);
  std::int64_t begin_session(std::int64_t student_id, std::int64_t t_ns, CoachMode mode);

  // Per practice: one transaction with the practice row, the student's new state and the
  // session's zone counts and accuracy. Rolled back as a whole on failure. With `end`, the
  // row carries the figure end's identity (a second one with the same identity is refused
  // by a unique index) and the same transaction drops the student's inbox rows stamped
  // before the end (they are no longer needed to rebuild anything).
  StoreStatus record_practice(std::int64_t student_id, std::int64_t session_id,
                              const PracticeResult& r, const StudentState& after,
                              const SessionStats& session,
                              const FigureEndId* end = nullptr) noexcept;
  // A figure end received and not scored, with the reason (one transaction, same inbox rule).
  StoreStatus record_loss(const FigureLoss& loss, std::int64_t now_ns) noexcept;
  // true: a practice or a loss with this identity is stored (a redelivered figure end).
  bool figure_end_known(const char* source, std::int64_t stamp_ns) noexcept;
  // The newest figure end stored (practice or loss) or marked handled: figure events stamped
  // before it are stale redeliveries. INT64_MIN when none.
  std::int64_t horizon_ns() const;
  std::vector<FigureLoss> losses() const;

  // The inbox of `dtr-coach run` (synchronous=NORMAL: a kill of the process loses nothing
  // written; a power cut may lose the last rows).
  StoreStatus journal(std::int64_t student_id, int kind, std::int64_t stamp_ns,
                      const std::uint8_t* payload, std::size_t size) noexcept;
  std::vector<InboxRow> inbox(std::int64_t student_id) const;
  // Drops inbox rows stamped before `before_ns` (the newest couple state row is kept: it is
  // the reference for the seq check after a restart) and raises the handled horizon.
  StoreStatus prune_inbox(std::int64_t student_id, std::int64_t before_ns) noexcept;
  StoreStatus end_session(std::int64_t session_id, std::int64_t t_ns) noexcept;

  // Diagnostics: PRAGMA integrity_check ("ok" when healthy) and the cross-table invariants
  // (empty when consistent): practice counts, per-figure counts, CPS of the last practice,
  // session zone counts.
  std::string integrity_check() const;
  std::vector<std::string> verify() const;
  std::int64_t practice_count() const;
  // Every stored practice of a student, in order.
  std::vector<StoredPractice> practices(std::int64_t student_id) const;

 private:
  struct Statements;
  void exec(const char* sql) const;
  void migrate(int from);
  StudentRecord load_student(std::int64_t id) const;
  StoreStatus set_sync(bool full) noexcept;
  // synchronous=FULL, BEGIN, and the exactly-once check of the figure end `end` if given
  // (rolled back when it is stored already); `what` names the BEGIN step in the error.
  StoreStatus begin_figure_transaction(const char* what, const FigureEndId* end) noexcept;
  [[noreturn]] void fail(const std::string& what) const;

  std::string path_;
  sqlite3* db_ = nullptr;
  std::unique_ptr<Statements> st_;
  StoreLimits limits_{};
};

}  // namespace dtr::coach
