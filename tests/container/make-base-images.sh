#!/usr/bin/env bash
# Makes the base images of docker/Dockerfile, debian:bookworm and debian:bookworm-slim, with
# debootstrap when podman has no copy and no registry answers: a minbase Debian 12 from the
# mirror of the host's apt sources, with the host's Debian sources (so apt inside the build goes
# where the host's apt goes) and the host's CA certificates (so apt and npm inside the build
# trust what the host trusts, a TLS-inspecting proxy's CA included). The slim image is the same
# with documentation, man pages and locales removed and excluded from later installs, as
# Debian's own slim image does.
# Usage: tests/container/make-base-images.sh   (root; podman, debootstrap: install-deps.sh --container)
set -euo pipefail
export CONTAINERS_CONF="${CONTAINERS_CONF:-$(cd "$(dirname "$0")" && pwd)/containers.conf}"

have() { podman image exists "docker.io/library/debian:$1"; }
if have bookworm && have bookworm-slim; then
  echo "make-base-images: debian:bookworm and debian:bookworm-slim present"
  exit 0
fi
if podman pull -q docker.io/library/debian:bookworm >/dev/null 2>&1 &&
  podman pull -q docker.io/library/debian:bookworm-slim >/dev/null 2>&1; then
  echo "make-base-images: pulled from docker.io"
  exit 0
fi

sources=/etc/apt/sources.list.d/debian.sources
mirror=$(awk '/^URIs:/ {print $2; exit}' "$sources")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo "make-base-images: debootstrap bookworm from $mirror"
debootstrap --variant=minbase bookworm "$work/root" "$mirror" >"$work/debootstrap.log" 2>&1 ||
  { tail -n 30 "$work/debootstrap.log"; exit 1; }
install -m 0644 "$sources" "$work/root/etc/apt/sources.list.d/debian.sources"
rm -f "$work/root/etc/apt/sources.list"
install -d "$work/root/etc/ssl/certs" "$work/root/usr/local/share/ca-certificates"
install -m 0644 /etc/ssl/certs/ca-certificates.crt "$work/root/etc/ssl/certs/"
find /usr/local/share/ca-certificates -name '*.crt' -exec install -m 0644 {} \
  "$work/root/usr/local/share/ca-certificates/" \;
rm -rf "$work/root/var/lib/apt/lists/"* "$work/root/var/cache/apt/"*.bin \
  "$work/root/var/cache/apt/archives/"*.deb
tar -C "$work/root" -c . | podman import -q - docker.io/library/debian:bookworm >/dev/null

cat >"$work/root/etc/dpkg/dpkg.cfg.d/slim" <<'CFG'
path-exclude /usr/share/doc/*
path-include /usr/share/doc/*/copyright
path-exclude /usr/share/man/*
path-exclude /usr/share/info/*
path-exclude /usr/share/locale/*
path-include /usr/share/locale/locale.alias
CFG
find "$work/root/usr/share/doc" -mindepth 1 ! -name copyright ! -type d -delete
rm -rf "$work/root/usr/share/man/"* "$work/root/usr/share/info/"*
find "$work/root/usr/share/locale" -mindepth 1 -maxdepth 1 ! -name locale.alias -exec rm -rf {} +
tar -C "$work/root" -c . | podman import -q - docker.io/library/debian:bookworm-slim >/dev/null
podman images --format '{{.Repository}}:{{.Tag}} {{.Size}}' | grep 'debian:bookworm'
