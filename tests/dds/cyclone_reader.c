/* An independent DDS reader: Eclipse Cyclone DDS (C API, types compiled from idl/dtr.idl
 * by Cyclone's own idlc). Reads dtr/ft/wrench (best effort) and dtr/coach/feedback
 * (reliable, transient local) written by Fast DDS and prints one line per sample:
 *   wrench stamp=S seq=Q fx=.. fy=.. fz=.. frame=F fault=B
 *   feedback stamp=S student=ID cps=.. zone=Z colour=C
 * Usage: cyclone_reader DOMAIN WRENCH_COUNT TIMEOUT_S. Exit 0 when WRENCH_COUNT wrench
 * samples and at least one feedback sample arrived before the timeout. */
#include <stdio.h>
#include <stdlib.h>

#include "dds/dds.h"
#include "dtr.h"

#define MAX_SAMPLES 64

int main(int argc, char** argv) {
  if (argc != 4) {
    fprintf(stderr, "usage: cyclone_reader DOMAIN WRENCH_COUNT TIMEOUT_S\n");
    return 2;
  }
  const dds_domainid_t domain = (dds_domainid_t)atoi(argv[1]);
  const int wanted = atoi(argv[2]);
  const int timeout_s = atoi(argv[3]);
  dds_entity_t participant = dds_create_participant(domain, NULL, NULL);
  if (participant < 0) {
    fprintf(stderr, "cyclone_reader: dds_create_participant: %s\n", dds_strretcode(-participant));
    return 1;
  }
  dds_entity_t wrench_topic =
      dds_create_topic(participant, &dtr_msg_Wrench_desc, "dtr/ft/wrench", NULL, NULL);
  dds_entity_t feedback_topic =
      dds_create_topic(participant, &dtr_msg_CoachFeedback_desc, "dtr/coach/feedback", NULL, NULL);
  dds_qos_t* stream_qos = dds_create_qos();
  dds_qset_reliability(stream_qos, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_history(stream_qos, DDS_HISTORY_KEEP_ALL, 0);
  dds_entity_t wrench_reader = dds_create_reader(participant, wrench_topic, stream_qos, NULL);
  dds_qos_t* latched_qos = dds_create_qos();
  dds_qset_reliability(latched_qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(latched_qos, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(latched_qos, DDS_HISTORY_KEEP_LAST, 16);
  dds_entity_t feedback_reader = dds_create_reader(participant, feedback_topic, latched_qos, NULL);
  if (wrench_reader < 0 || feedback_reader < 0) {
    fprintf(stderr, "cyclone_reader: cannot create the readers\n");
    return 1;
  }
  printf("ready\n");
  fflush(stdout);

  void* samples[MAX_SAMPLES] = {NULL};
  dds_sample_info_t infos[MAX_SAMPLES];
  int wrench_count = 0, feedback_count = 0;
  const dds_time_t end = dds_time() + DDS_SECS(timeout_s);
  while (dds_time() < end && (wrench_count < wanted || feedback_count < 1)) {
    int n = dds_take(wrench_reader, samples, infos, MAX_SAMPLES, MAX_SAMPLES);
    for (int i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      const dtr_msg_Wrench* w = (const dtr_msg_Wrench*)samples[i];
      printf("wrench stamp=%lld seq=%llu fx=%.17g fy=%.17g fz=%.17g frame=%s fault=%d\n",
             (long long)w->header.stamp_ns, (unsigned long long)w->header.seq, w->force[0],
             w->force[1], w->force[2], w->frame_id, (int)w->fault);
      ++wrench_count;
    }
    if (n > 0) dds_return_loan(wrench_reader, samples, n);
    n = dds_take(feedback_reader, samples, infos, MAX_SAMPLES, MAX_SAMPLES);
    for (int i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      const dtr_msg_CoachFeedback* f = (const dtr_msg_CoachFeedback*)samples[i];
      printf("feedback stamp=%lld student=%s cps=%.17g zone=%u colour=%u\n",
             (long long)f->header.stamp_ns, f->student_id, f->cps, (unsigned)f->online_zone,
             (unsigned)f->colour);
      ++feedback_count;
    }
    if (n > 0) dds_return_loan(feedback_reader, samples, n);
    fflush(stdout);
    dds_sleepfor(DDS_MSECS(2));
  }
  printf("done wrench=%d feedback=%d\n", wrench_count, feedback_count);
  dds_delete_qos(stream_qos);
  dds_delete_qos(latched_qos);
  dds_delete(participant);
  return (wrench_count >= wanted && feedback_count >= 1) ? 0 : 1;
}
