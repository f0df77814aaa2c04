#!/usr/bin/env bash
# Test certificates and Zenoh configs for the indoor graph over TLS with mutual
# authentication and access control (deploy/README.md, "TLS and access control").
#
#   deploy/tls/make-certs.sh OUT_DIR
#
# Writes into OUT_DIR (created; absolute paths inside the configs):
#   ca.pem                     the graph's certificate authority (ca-key.pem: keep it secret)
#   <name>.pem / <name>-key.pem  for router, edge, compute, viewer: CN = the name,
#                              SAN = localhost and 127.0.0.1
#   rogue.pem / rogue-key.pem  CN = edge, but signed by another CA (must be refused)
#   router.json5               Zenoh router: TLS listener, mTLS, access control
#   <name>.json5               Zenoh client config of each host and of `rogue`
#   nocert.json5               a TLS client without a certificate of its own
# Test certificates only: for a real deployment use your own CA and keep keys off the repo.
set -euo pipefail
out=${1:?usage: make-certs.sh OUT_DIR}
mkdir -p "$out"
out=$(cd "$out" && pwd)
days=30
command -v openssl >/dev/null || { echo "make-certs.sh: openssl is needed (Debian: apt-get install openssl)" >&2; exit 1; }

ca() { # name
    openssl req -x509 -newkey rsa:2048 -nodes -days "$days" -subj "/CN=$1" \
        -keyout "$out/$1-key.pem" -out "$out/$1.pem" 2>/dev/null
}
leaf() { # file-name common-name ca-name
    local ext="$out/$1.ext"
    printf 'subjectAltName=DNS:localhost,IP:127.0.0.1\nextendedKeyUsage=serverAuth,clientAuth\n' >"$ext"
    openssl req -newkey rsa:2048 -nodes -subj "/CN=$2" -keyout "$out/$1-key.pem" -out "$out/$1.csr" 2>/dev/null
    openssl x509 -req -in "$out/$1.csr" -CA "$out/$3.pem" -CAkey "$out/$3-key.pem" -CAcreateserial \
        -days "$days" -extfile "$ext" -out "$out/$1.pem" 2>/dev/null
    rm -f "$out/$1.csr" "$ext"
}

ca ca
ca other-ca
for name in router edge compute viewer; do leaf "$name" "$name" ca; done
leaf rogue edge other-ca

client() { # config-name cert-name (empty: no client certificate)
    local cert=""
    if [ -n "$2" ]; then
        cert="connect_certificate: \"$out/$2.pem\", connect_private_key: \"$out/$2-key.pem\","
    fi
    cat >"$out/$1.json5" <<JSON
{
  mode: "client",
  connect: { endpoints: ["tls/localhost:7447"] },
  listen: { endpoints: [] },
  scouting: { multicast: { enabled: false } },
  transport: { link: { tls: {
    root_ca_certificate: "$out/ca.pem",
    enable_mtls: true,
    $cert
  } } },
}
JSON
}
for name in edge compute viewer rogue; do client "$name" "$name"; done
client nocert ""

# Access control at the router: default deny; every authenticated host may subscribe to
# the graph and be delivered its messages, but each host may publish (and announce
# liveliness) only on the keys of the nodes placed on it in graphs/indoor-distributed.yaml.
# Keys: indoor/<instance>/<node>/<port>; liveliness: indoor/<instance>/<node>/<wiring>/<process>.
keys() { local k=""; for n in "$@"; do k="$k\"indoor/*/$n/**\", "; done; echo "$k"; }
cat >"$out/router.json5" <<JSON
{
  mode: "router",
  listen: { endpoints: ["tls/localhost:7447"] },
  scouting: { multicast: { enabled: false } },
  transport: { link: { tls: {
    root_ca_certificate: "$out/ca.pem",
    listen_certificate: "$out/router.pem",
    listen_private_key: "$out/router-key.pem",
    enable_mtls: true,
  } } },
  access_control: {
    enabled: true,
    default_permission: "deny",
    rules: [
      { id: "follow-the-graph", permission: "allow", flows: ["ingress", "egress"],
        messages: ["declare_subscriber", "declare_liveliness_subscriber", "liveliness_query"],
        key_exprs: ["indoor/**"] },
      { id: "deliver", permission: "allow", flows: ["egress"],
        messages: ["put", "liveliness_token", "reply"], key_exprs: ["indoor/**"] },
      { id: "edge-publishes", permission: "allow", flows: ["ingress"],
        messages: ["put", "liveliness_token"], key_exprs: [$(keys source denoise)] },
      { id: "compute-publishes", permission: "allow", flows: ["ingress"],
        messages: ["put", "liveliness_token"], key_exprs: [$(keys cluster features classify track)] },
      { id: "viewer-publishes", permission: "allow", flows: ["ingress"],
        messages: ["put", "liveliness_token"], key_exprs: [$(keys eval track-eval viewer log summary)] },
    ],
    subjects: [
      { id: "edge", cert_common_names: ["edge"] },
      { id: "compute", cert_common_names: ["compute"] },
      { id: "viewer", cert_common_names: ["viewer"] },
    ],
    policies: [
      { rules: ["follow-the-graph", "deliver"], subjects: ["edge", "compute", "viewer"] },
      { rules: ["edge-publishes"], subjects: ["edge"] },
      { rules: ["compute-publishes"], subjects: ["compute"] },
      { rules: ["viewer-publishes"], subjects: ["viewer"] },
    ],
  },
}
JSON
echo "make-certs.sh: wrote certificates and Zenoh configs to $out"
