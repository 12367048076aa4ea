#!/bin/sh
# A private CA, one certificate per process, the router's config with one ACL rule pair per
# teacher, and each process's client config. Usage: make-certs.sh OUT_DIR ROUTER_HOST [TEACHER...]
#
# A teacher's certificate has the teacher's identity as its common name (teacher-ada), the
# identity that teacher passes as --identity: under the router's ACL it may only touch keys
# with that chunk (schema/keys.py). dialogd's and robotd's common names are dialogd.showme
# and robotd.showme. OUT_DIR/router.json5 is deploy/zenoh/router.json5 with the teachers'
# rules put in and its certificate paths pointing at OUT_DIR; OUT_DIR/<teacher>-client.json5
# is deploy/zenoh/teacher-client.json5 with that teacher's certificate. Run the script again
# with the whole list to add a teacher (the CA is kept, so certificates already out stay
# valid). ROUTER_HOST is the router's DNS name as the others dial it.
set -eu
if [ $# -lt 2 ]; then
  echo "usage: make-certs.sh OUT_DIR ROUTER_HOST [TEACHER...]" >&2
  exit 2
fi
out=$1; router=$2; shift 2
here=$(cd "$(dirname "$0")/.." && pwd)
for who in "$@"; do  # the name rule of schema/keys.py: an identity is one key chunk
  if ! printf '%s\n' "$who" | grep -Eq '^[A-Za-z0-9][A-Za-z0-9._-]{0,63}$'; then
    echo "make-certs.sh: '$who' is not a usable identity: 1-64 letters, digits, '.', '_' or '-', starting with a letter or digit" >&2
    exit 2
  fi
  case $who in
    dialogd|robotd|router|ca|dialogd.showme|robotd.showme)
      echo "make-certs.sh: '$who' is taken by a daemon; pick another teacher name" >&2; exit 2 ;;
  esac
done
mkdir -p "$out"
out=$(cd "$out" && pwd)
cd "$out"
if [ ! -f ca.key ]; then
  openssl req -x509 -newkey rsa:2048 -nodes -days 825 -subj "/CN=showme-ca" \
    -keyout ca.key -out ca.pem 2>/dev/null
fi
issue() { # file common-name subject-alt-name
  openssl req -newkey rsa:2048 -nodes -subj "/CN=$2" -keyout "$1.key" -out "$1.csr" 2>/dev/null
  printf 'subjectAltName=%s\n' "$3" > "$1.ext"
  openssl x509 -req -in "$1.csr" -CA ca.pem -CAkey ca.key -CAcreateserial -days 825 \
    -extfile "$1.ext" -out "$1.pem" 2>/dev/null
  rm -f "$1.csr" "$1.ext"
}
issue router "$router" "DNS:$router,DNS:localhost,IP:127.0.0.1"
issue dialogd dialogd.showme DNS:dialogd.showme
issue robotd robotd.showme DNS:robotd.showme
for who in "$@"; do issue "$who" "$who" "DNS:$who"; done
chmod 600 ./*.key

# The teachers' ACL: a rule pair and a policy per teacher, put where the template says.
rules=""; subjects=""; policies=""
for who in "$@"; do
  rules="$rules      { id: \"$who-asks\", permission: \"allow\", flows: [\"ingress\"],
        messages: [\"query\", \"declare_subscriber\", \"liveliness_token\"],
        key_exprs: [\"showme/dialogd/$who/*\", \"showme/session/$who/**\",
                    \"showme/events/$who/**\", \"showme/alive/teacher/$who/**\"] },
      { id: \"$who-hears\", permission: \"allow\", flows: [\"egress\"],
        messages: [\"reply\", \"put\"],
        key_exprs: [\"showme/dialogd/$who/*\", \"showme/session/$who/**\",
                    \"showme/events/$who/**\"] },
"
  subjects="$subjects      { id: \"$who\", cert_common_names: [\"$who\"] },
"
  policies="$policies      { rules: [\"teacher-shares-in\", \"teacher-shares-out\", \"$who-asks\", \"$who-hears\"],
        subjects: [\"$who\"] },
"
done
RULES=$rules SUBJECTS=$subjects POLICIES=$policies CERTS=$out awk '
  /@teacher-rules/ { printf "%s", ENVIRON["RULES"]; next }
  /@teacher-subjects/ { printf "%s", ENVIRON["SUBJECTS"]; next }
  /@teacher-policies/ { printf "%s", ENVIRON["POLICIES"]; next }
  { gsub("/etc/showme/certs", ENVIRON["CERTS"]); print }
' "$here/zenoh/router.json5" > router.json5

# Each client's config: the router's address, this folder's certificates; a teacher's own.
client() { # template identity output
  sed -e "s|/etc/showme/certs|$out|g" -e "s|tls/showme-router:|tls/$router:|g" \
    -e "s|/teacher\.pem|/$2.pem|; s|/teacher\.key|/$2.key|" "$here/zenoh/$1" > "$3"
}
client dialogd-client.json5 dialogd dialogd-client.json5
client robotd-client.json5 robotd robotd-client.json5
for who in "$@"; do client teacher-client.json5 "$who" "$who-client.json5"; done
echo "certificates, router.json5 and the client configs in $out"
