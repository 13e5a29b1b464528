#!/usr/bin/env bash
# Nothing leaves the machine: run the two-process DDS exchange (every type, 1000 samples
# each) inside a network namespace that also has a real link (a veth pair to a second
# namespace, with an address and a route) and check that not one packet went out on it.
# Usage: loopback_only_test.sh TEST_BIN_DIR
set -u
bin_dir=$1
if [ "$(id -u)" -ne 0 ] || ! command -v ip >/dev/null; then
  echo "SKIP: needs root and iproute2 to create network namespaces"
  exit 0
fi
ns_a="dtr_lo_a_$$"
ns_b="dtr_lo_b_$$"
cleanup() { ip netns del "$ns_a" 2>/dev/null; ip netns del "$ns_b" 2>/dev/null; }
trap cleanup EXIT
ip netns add "$ns_a" && ip netns add "$ns_b" || { echo "FAIL: cannot create namespaces"; exit 1; }
ip link add veth_a netns "$ns_a" type veth peer name veth_b netns "$ns_b"
ip -n "$ns_a" link set lo up
ip -n "$ns_b" link set lo up
# No IPv6 on the link: router/neighbour solicitations would count as traffic.
ip netns exec "$ns_a" sysctl -q -w net.ipv6.conf.all.disable_ipv6=1
ip netns exec "$ns_b" sysctl -q -w net.ipv6.conf.all.disable_ipv6=1
ip -n "$ns_a" addr add 10.211.0.1/24 dev veth_a
ip -n "$ns_b" addr add 10.211.0.2/24 dev veth_b
ip -n "$ns_a" link set veth_a up
ip -n "$ns_b" link set veth_b up
# A default route through the link and a multicast route: a participant that ignored the
# loopback whitelist would send discovery or data here.
ip -n "$ns_a" route add default via 10.211.0.2
ip -n "$ns_a" route add 224.0.0.0/4 dev veth_a 2>/dev/null
before=$(ip netns exec "$ns_a" cat /sys/class/net/veth_a/statistics/tx_packets)
ip netns exec "$ns_a" "$bin_dir/test_common_dds_exchange" --gtest_filter='DdsExchange.*'
rc=$?
after=$(ip netns exec "$ns_a" cat /sys/class/net/veth_a/statistics/tx_packets)
sent=$((after - before))
echo "packets sent on the namespace's real link during the exchange: $sent"
if [ $rc -ne 0 ]; then echo "FAIL: the exchange itself failed (rc $rc)"; exit 1; fi
if [ "$sent" -ne 0 ]; then echo "FAIL: $sent packets left the loopback"; exit 1; fi
echo "PASS"
