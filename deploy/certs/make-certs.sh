#!/bin/sh
# A private CA and one certificate per process; the common names are the ACL subjects of
# deploy/zenoh/router.json5. Usage: make-certs.sh OUT_DIR ROUTER_HOSTNAME
set -eu
out=${1:-/etc/showme/certs}; router=${2:-showme-router}
mkdir -p "$out" && cd "$out"
openssl req -x509 -newkey rsa:2048 -nodes -days 825 -subj "/CN=showme-ca" \
  -keyout ca.key -out ca.pem 2>/dev/null
issue() { # name common-name subject-alt-name
  openssl req -newkey rsa:2048 -nodes -subj "/CN=$2" -keyout "$1.key" -out "$1.csr" 2>/dev/null
  printf 'subjectAltName=%s\n' "$3" > "$1.ext"
  openssl x509 -req -in "$1.csr" -CA ca.pem -CAkey ca.key -CAcreateserial -days 825 \
    -extfile "$1.ext" -out "$1.pem" 2>/dev/null
  rm -f "$1.csr" "$1.ext"
}
issue router "$router" "DNS:$router,DNS:localhost,IP:127.0.0.1"
for who in dialogd robotd teacher; do issue "$who" "$who.showme" "DNS:$who.showme"; done
chmod 600 ./*.key
echo "certificates in $out"
