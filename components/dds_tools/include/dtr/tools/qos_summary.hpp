#pragma once
// The QoS of one endpoint in the terms that decide matching and that a recording must
// keep: reliability, durability, history, deadline, liveliness, ownership. Converts from
// the DDS QoS objects and discovery data, to and from MCAP channel metadata ("dds.qos.*"
// keys), back to a DataWriterQos (replay), and checks the request/offered rules of the DDS
// specification (section 2.2.3) between a writer and a reader.
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/publisher/qos/WriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/subscriber/qos/ReaderQos.hpp>

#include <cstdint>
#include <map>
#include <string>

namespace dtr::tools {

struct QosSummary {
  enum class Reliability { best_effort, reliable };
  enum class Durability { volatile_, transient_local, transient, persistent };
  enum class History { keep_last, keep_all };
  enum class Liveliness { automatic, manual_by_participant, manual_by_topic };
  enum class Ownership { shared, exclusive };

  Reliability reliability = Reliability::best_effort;
  Durability durability = Durability::volatile_;
  History history = History::keep_last;
  std::int32_t depth = 1;
  std::int64_t deadline_ns = -1;        // -1 = infinite
  Liveliness liveliness = Liveliness::automatic;
  std::int64_t lease_ns = -1;           // -1 = infinite
  Ownership ownership = Ownership::shared;
  bool history_known = true;            // false for remote endpoints (not in discovery)

  static QosSummary from(const eprosima::fastdds::dds::DataWriterQos& q);
  static QosSummary from(const eprosima::fastdds::dds::DataReaderQos& q);
  static QosSummary from(const eprosima::fastdds::dds::WriterQos& q);  // discovery
  static QosSummary from(const eprosima::fastdds::dds::ReaderQos& q);  // discovery

  // "dds.qos.reliability" = "reliable", ..., "dds.qos.deadline_ns" = "5000000" / "inf".
  std::map<std::string, std::string> to_metadata() const;
  // Reads the keys back; missing keys keep the defaults above. Returns "" or the bad key.
  std::string from_metadata(const std::map<std::string, std::string>& m);
  // Overwrites the matching policies of `q` (history with KEEP_LAST depth or KEEP_ALL).
  void apply(eprosima::fastdds::dds::DataWriterQos& q) const;

  // "reliable, transient_local, keep_last 1, deadline 5 ms, liveliness automatic 3 s".
  std::string text() const;
};

// "" when a writer offering `w` matches a reader requesting `r`; else every reason, e.g.
// "writer best_effort < reader reliable; writer deadline 20 ms > reader 5 ms".
std::string qos_incompatibility(const QosSummary& w, const QosSummary& r);

const char* reliability_name(QosSummary::Reliability v) noexcept;
const char* durability_name(QosSummary::Durability v) noexcept;
const char* liveliness_name(QosSummary::Liveliness v) noexcept;
// "5 ms", "3 s", "inf".
std::string duration_text(std::int64_t ns);

}  // namespace dtr::tools
