#!/usr/bin/env bash
# make-pki.sh DIR: the DDS Security files of the robot (docs/security.md).
#
#   DIR/ca/ca.cert.pem          the CA (identity CA and permissions CA), ECDSA P-256
#   DIR/ca/ca.key.pem           its key: keep it off the robot once the files are made
#   DIR/governance.xml, .p7s    the domain governance, signed by the CA
#   DIR/<identity>/cert.pem     one certificate per identity (CN=<identity>,O=DTR,C=CH)
#   DIR/<identity>/key.pem      its private key (0600)
#   DIR/<identity>/permissions.xml, .p7s   what it may publish and subscribe, signed
#
# Identities: the components (ft_sensor joint_servo leg_tracker admittance coach face sim
# launcher), the tools (monitor recorder replay) and the operator (the person in charge:
# `dtr-monitor stop|reset`, the simulated teacher of `dtr-launch lesson`).
#
# Least privilege (every identity subscribes to every dtr/ topic):
#   dtr/joints/command            admittance only
#   dtr/coach/*                   coach only
#   dtr/safety/operator           operator only (its STOP, CLEAR_OWN and RESET: the only reset
#                                 the components obey, see docs/security.md)
#   dtr/safety/stop               the components (not the operator, monitor, recorder, replay)
#   dtr/health                    the components and the recorder (its own health)
#   monitor                       publishes nothing
#   replay                        sensor and state topics only, never a command topic
#
# Options: --days N (validity, default 3650), --force (replace an existing DIR).
# Needs openssl (Debian package openssl). Signed with `openssl smime -sign -text`: Fast DDS
# 2.9 verifies the documents with PKCS7_TEXT and refuses them without -text.
set -euo pipefail

usage() { echo "usage: $0 DIR [--days N] [--force]" >&2; exit 2; }
[ $# -ge 1 ] || usage
dir=""
days=3650
force=0
while [ $# -gt 0 ]; do
  case "$1" in
    --days) [ $# -ge 2 ] || usage; days="$2"; shift 2 ;;
    --force) force=1; shift ;;
    -h|--help) sed -n '2,30p' "$0"; exit 0 ;;
    -*) echo "make-pki.sh: unknown option $1" >&2; usage ;;
    *) [ -z "$dir" ] || usage; dir="$1"; shift ;;
  esac
done
[ -n "$dir" ] || usage
case "$days" in ''|*[!0-9]*) echo "make-pki.sh: --days must be a positive integer, got '$days'" >&2; exit 2 ;; esac
command -v openssl >/dev/null || { echo "make-pki.sh: openssl not found (apt-get install openssl)" >&2; exit 1; }
if [ -e "$dir/ca/ca.cert.pem" ] && [ "$force" -ne 1 ]; then
  echo "make-pki.sh: $dir already holds a PKI (use --force to replace it)" >&2
  exit 1
fi

umask 077
mkdir -p "$dir/ca"
dir="$(cd "$dir" && pwd)"
chmod 0755 "$dir"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

identities=(ft_sensor joint_servo leg_tracker admittance coach face sim launcher foxglove
            monitor recorder replay operator)

# --- CA ---
openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$dir/ca/ca.key.pem" 2>/dev/null
cat >"$tmp/ca.cnf" <<'EOF'
[req]
distinguished_name = dn
prompt = no
[dn]
C = CH
O = DTR
CN = DTR robot CA
[v3_ca]
basicConstraints = critical, CA:TRUE
keyUsage = critical, keyCertSign, cRLSign, digitalSignature
subjectKeyIdentifier = hash
[v3_leaf]
basicConstraints = critical, CA:FALSE
keyUsage = critical, digitalSignature, keyAgreement
subjectKeyIdentifier = hash
authorityKeyIdentifier = keyid
EOF
openssl req -x509 -new -key "$dir/ca/ca.key.pem" -sha256 -days "$days" -config "$tmp/ca.cnf" \
  -extensions v3_ca -out "$dir/ca/ca.cert.pem"
chmod 0644 "$dir/ca/ca.cert.pem"
chmod 0755 "$dir/ca"   # the certificate is public; ca.key.pem stays 0600

sign() {  # sign IN.xml OUT.p7s
  openssl smime -sign -text -in "$1" -out "$2" -signer "$dir/ca/ca.cert.pem" \
    -inkey "$dir/ca/ca.key.pem"
  chmod 0644 "$2"
}

not_before="$(date -u -d '-1 day' +%Y-%m-%dT%H:%M:%S)"
not_after="$(date -u -d "+$days days" +%Y-%m-%dT%H:%M:%S)"
domains='<domains><id_range><min>0</min><max>232</max></id_range></domains>'

# --- governance ---
# Encrypted data: the command topics (joint command, stop, operator, gains, feedback).
# Every other topic: read and write access control (only what the permissions grant), and
# every RTPS message is signed (rtps_protection SIGN), so nothing unauthenticated is taken.
topic_rule() {  # topic_rule EXPR METADATA DATA
  cat <<EOF
        <topic_rule>
          <topic_expression>$1</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>$2</metadata_protection_kind>
          <data_protection_kind>$3</data_protection_kind>
        </topic_rule>
EOF
}
{
  cat <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<!-- DTR domain governance (scripts/make-pki.sh, docs/security.md). -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      $domains
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>SIGN</rtps_protection_kind>
      <topic_access_rules>
EOF
  for t in dtr/joints/command dtr/safety/stop dtr/safety/operator dtr/coach/gains dtr/coach/feedback; do
    topic_rule "$t" ENCRYPT ENCRYPT
  done
  topic_rule '*' NONE NONE
  cat <<EOF
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF
} >"$dir/governance.xml"
chmod 0644 "$dir/governance.xml"
sign "$dir/governance.xml" "$dir/governance.p7s"

# --- identities ---
publishes() {  # what each identity may write
  case "$1" in
    ft_sensor)   echo "dtr/ft/wrench dtr/safety/stop dtr/health" ;;
    joint_servo) echo "dtr/joints/state dtr/safety/stop dtr/health" ;;
    leg_tracker) echo "dtr/legs dtr/laser/scan dtr/safety/stop dtr/health" ;;
    admittance)  echo "dtr/joints/command dtr/couple/state dtr/lesson/figure dtr/admittance/inputs dtr/safety/stop dtr/health" ;;
    coach)       echo "dtr/coach/gains dtr/coach/feedback dtr/coach/inputs dtr/safety/stop dtr/health" ;;
    face)        echo "dtr/safety/stop dtr/health" ;;
    sim)         echo "dtr/sim/truth dtr/safety/stop dtr/health" ;;
    launcher)    echo "dtr/safety/stop dtr/health" ;;
    monitor)     echo "" ;;
    recorder)    echo "dtr/health" ;;
    foxglove)    echo "dtr/health" ;;
    replay)      echo "dtr/ft/wrench dtr/joints/state dtr/laser/scan dtr/legs dtr/couple/state dtr/lesson/figure dtr/admittance/inputs dtr/sim/truth dtr/health" ;;
    operator)    echo "dtr/safety/operator" ;;
    *) echo "make-pki.sh: no permissions for identity '$1'" >&2; exit 1 ;;
  esac
}

for id in "${identities[@]}"; do
  d="$dir/$id"
  mkdir -p "$d"
  chmod 0755 "$d"
  openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$d/key.pem" 2>/dev/null
  chmod 0600 "$d/key.pem"
  openssl req -new -key "$d/key.pem" -subj "/C=CH/O=DTR/CN=$id" -out "$tmp/$id.csr"
  openssl x509 -req -in "$tmp/$id.csr" -CA "$dir/ca/ca.cert.pem" -CAkey "$dir/ca/ca.key.pem" \
    -CAcreateserial -CAserial "$tmp/ca.srl" -sha256 -days "$days" -extfile "$tmp/ca.cnf" \
    -extensions v3_leaf -out "$d/cert.pem" 2>/dev/null
  chmod 0644 "$d/cert.pem"
  # Fast DDS compares the grant's subject with the certificate's in RFC 2253 order.
  subject="$(openssl x509 -in "$d/cert.pem" -noout -subject -nameopt RFC2253)"
  subject="${subject#subject=}"
  {
    cat <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<!-- Permissions of identity '$id' (scripts/make-pki.sh, docs/security.md). -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="dtr_$id">
      <subject_name>$subject</subject_name>
      <validity>
        <not_before>$not_before</not_before>
        <not_after>$not_after</not_after>
      </validity>
      <allow_rule>
        $domains
EOF
    pub="$(publishes "$id")"
    if [ -n "$pub" ]; then
      echo "        <publish>"
      echo "          <topics>"
      for t in $pub; do echo "            <topic>$t</topic>"; done
      echo "          </topics>"
      echo "        </publish>"
    fi
    cat <<EOF
        <subscribe>
          <topics>
            <topic>dtr/*</topic>
          </topics>
        </subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
  } >"$d/permissions.xml"
  chmod 0644 "$d/permissions.xml"
  sign "$d/permissions.xml" "$d/permissions.p7s"
done

echo "make-pki.sh: CA, governance and ${#identities[@]} identities in $dir (${identities[*]})"
