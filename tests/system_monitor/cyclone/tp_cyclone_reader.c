/* tp-cyclone-reader: a trackpilot topic read by Eclipse Cyclone DDS, a DDS implementation
 * trackpilot does not use, with C types that idlc generates from the same idl/ files.
 *
 * It proves the bus is open: another vendor's reader discovers trackpilot's Fast DDS writers
 * and decodes their samples. It prints one line per sample (every field, doubles with 17
 * significant digits, so a test can compare them with what trackpilot's own reader got):
 *
 *   truth vehicle_id=tp1 seq=3 stamp_ns=100000000 x_m=... y_m=... yaw_rad=... vx_m_s=... ...
 *   health vehicle_id=tp1 service=plant seq=2 stamp_ns=... state=1 steps=... last_error=
 *
 * then "matched_publications=N received=M". Network settings come from CYCLONEDDS_URI.
 *
 * Usage: tp-cyclone-reader --domain D --topic truth|health [--samples N] [--timeout-s S]
 * Exit: 0 when N samples arrived, 3 when fewer arrived before the timeout, 2 bad arguments,
 * 1 a DDS error. QoS follow deploy/dds/trackpilot.xml: truth is the "state" class (best effort,
 * volatile), health the "diagnostics" class (reliable, transient local, one per instance). */
#include <dds/dds.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "system.h"

enum { MAX_BATCH = 64 };

static int usage(const char* why) {
  fprintf(stderr,
          "tp-cyclone-reader: %s\nusage: tp-cyclone-reader --domain D --topic truth|health "
          "[--samples N] [--timeout-s S]\n",
          why);
  return 2;
}

static int parse_long(const char* s, long lo, long hi, long* out) {
  char* end = NULL;
  const long v = strtol(s, &end, 10);
  if (end == s || *end != '\0' || v < lo || v > hi) return 0;
  *out = v;
  return 1;
}

static void print_truth(const tp_msg_PlantTruth* m) {
  printf(
      "truth vehicle_id=%s seq=%u stamp_ns=%lld x_m=%.17g y_m=%.17g yaw_rad=%.17g vx_m_s=%.17g "
      "vy_m_s=%.17g yaw_rate_rad_s=%.17g left_rad_s=%.17g right_rad_s=%.17g slip_left=%.17g "
      "slip_right=%.17g traction_left_n=%.17g traction_right_n=%.17g hose_fx_n=%.17g "
      "hose_fy_n=%.17g\n",
      m->vehicle_id, (unsigned)m->hdr.seq, (long long)m->hdr.stamp_ns, m->pose.x_m, m->pose.y_m,
      m->pose.yaw_rad, m->vx_m_s, m->vy_m_s, m->yaw_rate_rad_s, m->left_rad_s, m->right_rad_s,
      m->slip_left, m->slip_right, m->traction_left_n, m->traction_right_n, m->hose_fx_n,
      m->hose_fy_n);
}

static void print_health(const tp_msg_Health* m) {
  printf("health vehicle_id=%s service=%s seq=%u stamp_ns=%lld state=%u steps=%llu last_error=%s\n",
         m->vehicle_id, m->service, (unsigned)m->hdr.seq, (long long)m->hdr.stamp_ns,
         (unsigned)m->state, (unsigned long long)m->steps, m->last_error);
}

int main(int argc, char** argv) {
  long domain = -1, samples = 10, timeout_s = 20;
  const char* kind = NULL;
  for (int i = 1; i < argc; ++i) {
    const char* a = argv[i];
    if (i + 1 >= argc) return usage("an option lacks its value");
    const char* v = argv[++i];
    if (strcmp(a, "--domain") == 0) {
      if (!parse_long(v, 0, 232, &domain)) return usage("--domain must be 0-232");
    } else if (strcmp(a, "--topic") == 0) {
      kind = v;
    } else if (strcmp(a, "--samples") == 0) {
      if (!parse_long(v, 1, 100000, &samples)) return usage("--samples must be 1-100000");
    } else if (strcmp(a, "--timeout-s") == 0) {
      if (!parse_long(v, 1, 3600, &timeout_s)) return usage("--timeout-s must be 1-3600");
    } else {
      return usage("unknown option");
    }
  }
  if (domain < 0) return usage("--domain is required");
  if (kind == NULL || (strcmp(kind, "truth") != 0 && strcmp(kind, "health") != 0))
    return usage("--topic must be truth or health");
  const int is_truth = strcmp(kind, "truth") == 0;

  const dds_entity_t pp = dds_create_participant((dds_domainid_t)domain, NULL, NULL);
  if (pp < 0) {
    fprintf(stderr, "tp-cyclone-reader: cannot create participant: %s\n", dds_strretcode(-pp));
    return 1;
  }
  const dds_entity_t topic =
      is_truth ? dds_create_topic(pp, &tp_msg_PlantTruth_desc, "tp/sim/truth", NULL, NULL)
               : dds_create_topic(pp, &tp_msg_Health_desc, "tp/diag/health", NULL, NULL);
  if (topic < 0) {
    fprintf(stderr, "tp-cyclone-reader: cannot create topic: %s\n", dds_strretcode(-topic));
    dds_delete(pp);
    return 1;
  }
  dds_qos_t* qos = dds_create_qos();
  if (is_truth) {
    dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
    dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
    dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 100);
  } else {
    dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
    dds_qset_durability(qos, DDS_DURABILITY_TRANSIENT_LOCAL);
    dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1);
  }
  const dds_entity_t reader = dds_create_reader(pp, topic, qos, NULL);
  dds_delete_qos(qos);
  if (reader < 0) {
    fprintf(stderr, "tp-cyclone-reader: cannot create reader: %s\n", dds_strretcode(-reader));
    dds_delete(pp);
    return 1;
  }
  const dds_entity_t ws = dds_create_waitset(pp);
  const dds_entity_t rc = dds_create_readcondition(reader, DDS_ANY_STATE);
  dds_waitset_attach(ws, rc, reader);

  void* buf[MAX_BATCH];
  dds_sample_info_t info[MAX_BATCH];
  memset(buf, 0, sizeof buf);
  long received = 0;
  const dds_time_t until = dds_time() + DDS_SECS(timeout_s);
  while (received < samples && dds_time() < until) {
    dds_waitset_wait_until(ws, NULL, 0, until);
    const int n = dds_take(reader, buf, info, MAX_BATCH, MAX_BATCH);
    if (n < 0) {
      fprintf(stderr, "tp-cyclone-reader: take failed: %s\n", dds_strretcode(-n));
      break;
    }
    for (int i = 0; i < n && received < samples; ++i) {
      if (!info[i].valid_data) continue;
      if (is_truth)
        print_truth((const tp_msg_PlantTruth*)buf[i]);
      else
        print_health((const tp_msg_Health*)buf[i]);
      ++received;
    }
    if (n > 0) dds_return_loan(reader, buf, n);
  }
  dds_subscription_matched_status_t st;
  memset(&st, 0, sizeof st);
  dds_get_subscription_matched_status(reader, &st);
  printf("matched_publications=%u received=%ld\n", (unsigned)st.total_count, received);
  fflush(stdout);
  dds_delete(pp);
  return received >= samples ? 0 : 3;
}
