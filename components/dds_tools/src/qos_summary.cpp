#include "dtr/tools/qos_summary.hpp"

#include <charconv>

namespace dtr::tools {
namespace fdds = eprosima::fastdds::dds;

namespace {

std::int64_t to_ns(const eprosima::fastrtps::Duration_t& d) {
  if (d == eprosima::fastrtps::c_TimeInfinite || d.seconds >= 0x7fffffff) return -1;
  return static_cast<std::int64_t>(d.seconds) * 1000000000LL + static_cast<std::int64_t>(d.nanosec);
}

eprosima::fastrtps::Duration_t from_ns(std::int64_t ns) {
  if (ns < 0) return eprosima::fastrtps::c_TimeInfinite;
  return eprosima::fastrtps::Duration_t(static_cast<std::int32_t>(ns / 1000000000LL),
                                        static_cast<std::uint32_t>(ns % 1000000000LL));
}

QosSummary::Reliability rel(fdds::ReliabilityQosPolicyKind k) {
  return k == fdds::RELIABLE_RELIABILITY_QOS ? QosSummary::Reliability::reliable
                                             : QosSummary::Reliability::best_effort;
}
QosSummary::Durability dur(fdds::DurabilityQosPolicyKind k) {
  switch (k) {
    case fdds::TRANSIENT_LOCAL_DURABILITY_QOS: return QosSummary::Durability::transient_local;
    case fdds::TRANSIENT_DURABILITY_QOS: return QosSummary::Durability::transient;
    case fdds::PERSISTENT_DURABILITY_QOS: return QosSummary::Durability::persistent;
    default: return QosSummary::Durability::volatile_;
  }
}
QosSummary::Liveliness live(fdds::LivelinessQosPolicyKind k) {
  switch (k) {
    case fdds::MANUAL_BY_PARTICIPANT_LIVELINESS_QOS: return QosSummary::Liveliness::manual_by_participant;
    case fdds::MANUAL_BY_TOPIC_LIVELINESS_QOS: return QosSummary::Liveliness::manual_by_topic;
    default: return QosSummary::Liveliness::automatic;
  }
}

template <typename Q>
void common(QosSummary& s, const Q& q) {
  s.reliability = rel(q.reliability().kind);
  s.durability = dur(q.durability().kind);
  s.deadline_ns = to_ns(q.deadline().period);
  s.liveliness = live(q.liveliness().kind);
  s.lease_ns = to_ns(q.liveliness().lease_duration);
  s.ownership = q.ownership().kind == fdds::EXCLUSIVE_OWNERSHIP_QOS ? QosSummary::Ownership::exclusive
                                                                   : QosSummary::Ownership::shared;
  s.history = q.history().kind == fdds::KEEP_ALL_HISTORY_QOS ? QosSummary::History::keep_all
                                                            : QosSummary::History::keep_last;
  s.depth = q.history().depth;
}

template <typename Q>
void wire(QosSummary& s, const Q& q) {
  s.reliability = rel(q.m_reliability.kind);
  s.durability = dur(q.m_durability.kind);
  s.deadline_ns = to_ns(q.m_deadline.period);
  s.liveliness = live(q.m_liveliness.kind);
  s.lease_ns = to_ns(q.m_liveliness.lease_duration);
  s.ownership = q.m_ownership.kind == fdds::EXCLUSIVE_OWNERSHIP_QOS ? QosSummary::Ownership::exclusive
                                                                   : QosSummary::Ownership::shared;
  s.history_known = false;
}

bool parse_ns(const std::string& v, std::int64_t& out) {
  if (v == "inf") {
    out = -1;
    return true;
  }
  const auto r = std::from_chars(v.data(), v.data() + v.size(), out);
  return r.ec == std::errc() && r.ptr == v.data() + v.size() && out >= 0;
}

}  // namespace

QosSummary QosSummary::from(const fdds::DataWriterQos& q) {
  QosSummary s;
  common(s, q);
  return s;
}
QosSummary QosSummary::from(const fdds::DataReaderQos& q) {
  QosSummary s;
  common(s, q);
  return s;
}
QosSummary QosSummary::from(const fdds::WriterQos& q) {
  QosSummary s;
  wire(s, q);
  return s;
}
QosSummary QosSummary::from(const fdds::ReaderQos& q) {
  QosSummary s;
  wire(s, q);
  return s;
}

const char* reliability_name(QosSummary::Reliability v) noexcept {
  return v == QosSummary::Reliability::reliable ? "reliable" : "best_effort";
}
const char* durability_name(QosSummary::Durability v) noexcept {
  switch (v) {
    case QosSummary::Durability::volatile_: return "volatile";
    case QosSummary::Durability::transient_local: return "transient_local";
    case QosSummary::Durability::transient: return "transient";
    case QosSummary::Durability::persistent: return "persistent";
  }
  return "?";
}
const char* liveliness_name(QosSummary::Liveliness v) noexcept {
  switch (v) {
    case QosSummary::Liveliness::automatic: return "automatic";
    case QosSummary::Liveliness::manual_by_participant: return "manual_by_participant";
    case QosSummary::Liveliness::manual_by_topic: return "manual_by_topic";
  }
  return "?";
}

std::string duration_text(std::int64_t ns) {
  if (ns < 0) return "inf";
  if (ns % 1000000000LL == 0) return std::to_string(ns / 1000000000LL) + " s";
  if (ns % 1000000LL == 0) return std::to_string(ns / 1000000LL) + " ms";
  if (ns % 1000LL == 0) return std::to_string(ns / 1000LL) + " us";
  return std::to_string(ns) + " ns";
}

std::map<std::string, std::string> QosSummary::to_metadata() const {
  std::map<std::string, std::string> m;
  m["dds.qos.reliability"] = reliability_name(reliability);
  m["dds.qos.durability"] = durability_name(durability);
  if (history_known) {
    m["dds.qos.history"] = history == History::keep_all ? "keep_all" : "keep_last";
    m["dds.qos.depth"] = std::to_string(depth);
  }
  m["dds.qos.deadline_ns"] = deadline_ns < 0 ? "inf" : std::to_string(deadline_ns);
  m["dds.qos.liveliness"] = liveliness_name(liveliness);
  m["dds.qos.lease_duration_ns"] = lease_ns < 0 ? "inf" : std::to_string(lease_ns);
  m["dds.qos.ownership"] = ownership == Ownership::exclusive ? "exclusive" : "shared";
  return m;
}

std::string QosSummary::from_metadata(const std::map<std::string, std::string>& m) {
  auto get = [&](const char* k) -> const std::string* {
    auto it = m.find(k);
    return it == m.end() ? nullptr : &it->second;
  };
  if (auto v = get("dds.qos.reliability")) {
    if (*v == "reliable") reliability = Reliability::reliable;
    else if (*v == "best_effort") reliability = Reliability::best_effort;
    else return "dds.qos.reliability = " + *v;
  }
  if (auto v = get("dds.qos.durability")) {
    if (*v == "volatile") durability = Durability::volatile_;
    else if (*v == "transient_local") durability = Durability::transient_local;
    else if (*v == "transient") durability = Durability::transient;
    else if (*v == "persistent") durability = Durability::persistent;
    else return "dds.qos.durability = " + *v;
  }
  if (auto v = get("dds.qos.history")) {
    if (*v == "keep_last") history = History::keep_last;
    else if (*v == "keep_all") history = History::keep_all;
    else return "dds.qos.history = " + *v;
  }
  if (auto v = get("dds.qos.depth")) {
    const auto r = std::from_chars(v->data(), v->data() + v->size(), depth);
    if (r.ec != std::errc() || r.ptr != v->data() + v->size() || depth < 1) return "dds.qos.depth = " + *v;
  }
  if (auto v = get("dds.qos.deadline_ns"); v && !parse_ns(*v, deadline_ns)) return "dds.qos.deadline_ns = " + *v;
  if (auto v = get("dds.qos.liveliness")) {
    if (*v == "automatic") liveliness = Liveliness::automatic;
    else if (*v == "manual_by_participant") liveliness = Liveliness::manual_by_participant;
    else if (*v == "manual_by_topic") liveliness = Liveliness::manual_by_topic;
    else return "dds.qos.liveliness = " + *v;
  }
  if (auto v = get("dds.qos.lease_duration_ns"); v && !parse_ns(*v, lease_ns)) {
    return "dds.qos.lease_duration_ns = " + *v;
  }
  if (auto v = get("dds.qos.ownership")) {
    if (*v == "shared") ownership = Ownership::shared;
    else if (*v == "exclusive") ownership = Ownership::exclusive;
    else return "dds.qos.ownership = " + *v;
  }
  return "";
}

void QosSummary::apply(fdds::DataWriterQos& q) const {
  q.reliability().kind = reliability == Reliability::reliable ? fdds::RELIABLE_RELIABILITY_QOS
                                                              : fdds::BEST_EFFORT_RELIABILITY_QOS;
  switch (durability) {
    case Durability::volatile_: q.durability().kind = fdds::VOLATILE_DURABILITY_QOS; break;
    case Durability::transient_local: q.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS; break;
    case Durability::transient: q.durability().kind = fdds::TRANSIENT_DURABILITY_QOS; break;
    case Durability::persistent: q.durability().kind = fdds::PERSISTENT_DURABILITY_QOS; break;
  }
  q.history().kind = history == History::keep_all ? fdds::KEEP_ALL_HISTORY_QOS : fdds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = depth;
  q.deadline().period = from_ns(deadline_ns);
  switch (liveliness) {
    case Liveliness::automatic: q.liveliness().kind = fdds::AUTOMATIC_LIVELINESS_QOS; break;
    case Liveliness::manual_by_participant: q.liveliness().kind = fdds::MANUAL_BY_PARTICIPANT_LIVELINESS_QOS; break;
    case Liveliness::manual_by_topic: q.liveliness().kind = fdds::MANUAL_BY_TOPIC_LIVELINESS_QOS; break;
  }
  q.liveliness().lease_duration = from_ns(lease_ns);
  if (lease_ns >= 0) {
    // Announce at a third of the lease, as our profiles do (3 s lease, 1 s period).
    q.liveliness().announcement_period = from_ns(lease_ns / 3);
  }
  q.ownership().kind = ownership == Ownership::exclusive ? fdds::EXCLUSIVE_OWNERSHIP_QOS
                                                         : fdds::SHARED_OWNERSHIP_QOS;
}

std::string QosSummary::text() const {
  std::string s = std::string(reliability_name(reliability)) + ", " + durability_name(durability);
  if (history_known) {
    s += history == History::keep_all ? ", keep_all" : ", keep_last " + std::to_string(depth);
  }
  if (deadline_ns >= 0) s += ", deadline " + duration_text(deadline_ns);
  s += ", liveliness " + std::string(liveliness_name(liveliness));
  if (lease_ns >= 0) s += " " + duration_text(lease_ns);
  if (ownership == Ownership::exclusive) s += ", exclusive";
  return s;
}

std::string qos_incompatibility(const QosSummary& w, const QosSummary& r) {
  std::string out;
  auto add = [&](const std::string& s) { out += (out.empty() ? "" : "; ") + s; };
  if (static_cast<int>(w.reliability) < static_cast<int>(r.reliability)) {
    add(std::string("writer ") + reliability_name(w.reliability) + " < reader " +
        reliability_name(r.reliability));
  }
  if (static_cast<int>(w.durability) < static_cast<int>(r.durability)) {
    add(std::string("writer ") + durability_name(w.durability) + " < reader " +
        durability_name(r.durability));
  }
  // Deadline: offered period must be <= requested (infinite = largest).
  auto longer = [](std::int64_t a, std::int64_t b) {  // a > b with -1 = inf
    if (a < 0) return b >= 0;
    return b >= 0 && a > b;
  };
  if (longer(w.deadline_ns, r.deadline_ns)) {
    add("writer deadline " + duration_text(w.deadline_ns) + " > reader " + duration_text(r.deadline_ns));
  }
  if (static_cast<int>(w.liveliness) < static_cast<int>(r.liveliness)) {
    add(std::string("writer liveliness ") + liveliness_name(w.liveliness) + " < reader " +
        liveliness_name(r.liveliness));
  }
  if (longer(w.lease_ns, r.lease_ns)) {
    add("writer lease " + duration_text(w.lease_ns) + " > reader " + duration_text(r.lease_ns));
  }
  if (w.ownership != r.ownership) add("ownership differs");
  return out;
}

}  // namespace dtr::tools
