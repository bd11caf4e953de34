# subfdc-server in a container: a build stage that compiles and tests on Debian 12 (bookworm), and
# a slim runtime stage with only the shared libraries the binaries load.
#   docker build -f docker/Dockerfile -t subfdc .
#   podman build --format docker -f docker/Dockerfile -t subfdc .   (podman keeps HEALTHCHECK
#                                                                     only in the docker format)
#   docker run --rm -p 127.0.0.1:8080:8080 subfdc
# The build-stage package list is scripts/install-deps.sh's (tests/contract/docker.test.js checks
# that they stay in step). tests/container/test-image.sh builds the image and checks it running.

FROM debian:bookworm AS build
ARG DEBIAN_FRONTEND=noninteractive
RUN apt-get update \
 && apt-get install -y -q --no-install-recommends \
      build-essential cmake pkg-config git clang-format curl ca-certificates \
      libeigen3-dev libsundials-dev libslicot-dev \
      libboost-dev libspectra-dev \
      libosmesa6-dev libfreetype-dev fonts-dejavu-core libpng-dev \
      libcpp-httplib-dev nlohmann-json3-dev prometheus-cpp-dev libsqlite3-dev \
      openmpi-bin libopenmpi-dev \
      googletest libgtest-dev libgmock-dev libbenchmark-dev \
      python3 python3-numpy python3-scipy \
      nodejs npm \
 && rm -rf /var/lib/apt/lists/*
WORKDIR /src
COPY . .
# Build as scripts/test.sh (CI) builds, with the same build type and flags, so the image gets
# no warning CI has not seen; run a smoke test of the build, then install the binaries stripped
# into a prefix the runtime stage copies. CI builds and runs the whole suite on the same sources;
# the smoke test here is the API contract tests, which start the built server and are the one
# run of the tests on Debian's own Node.js 18 (CI's machine has another). So by default only the
# installed binaries are built. Every test: SUBFDC_BUILD_TARGETS=all SUBFDC_CTEST_ARGS="-R .".
ARG SUBFDC_BUILD_TARGETS="subfdc-server subfdc subfdc-mpi"
ARG SUBFDC_CTEST_ARGS="-R ^contract_tests$"
RUN cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSUBFDC_WERROR=ON -DCMAKE_UNITY_BUILD=ON \
      -DSUBFDC_BUILD_BENCHMARKS=OFF \
 && cmake --build build -j"$(nproc)" --target $SUBFDC_BUILD_TARGETS \
 && (cd tests/contract && npm ci --no-audit --no-fund) \
 && ctest --test-dir build --output-on-failure -j"$(nproc)" $SUBFDC_CTEST_ARGS \
 && cmake --install build --prefix /opt/subfdc --strip

FROM debian:bookworm-slim AS runtime
ARG DEBIAN_FRONTEND=noninteractive
# The shared libraries the binaries load (`ldd`), from the build packages above. Of SUNDIALS only
# CVODE and ARKODE: the serial vector, dense matrix and dense solver sim/ links are not among
# the binaries' needed libraries, and libsundials-sunlinsol3 would bring PETSc, Open MPI, hypre
# and MUMPS.
RUN apt-get update \
 && apt-get install -y -q --no-install-recommends \
      libcpp-httplib0.11 libprometheus-cpp-core1.0 \
      libsundials-arkode5 libsundials-cvode6 libslicot0 \
      libosmesa6 libfreetype6 libpng16-16 fonts-dejavu-core libsqlite3-0 \
 && rm -rf /var/lib/apt/lists/* \
 && useradd --system --uid 10001 --create-home --home-dir /var/lib/subfdc subfdc \
 && install -d -o subfdc -g subfdc -m 0750 /var/lib/subfdc/data
COPY --from=build /opt/subfdc/bin/subfdc-server /opt/subfdc/bin/subfdc /usr/local/bin/
# A library missing here would only show when the container starts (exit 127): fail the build.
RUN ! ldd /usr/local/bin/subfdc-server /usr/local/bin/subfdc | grep 'not found' \
 && subfdc-server --help >/dev/null && subfdc --help >/dev/null
USER subfdc
WORKDIR /var/lib/subfdc
# Inside the container the server listens on every interface; publish the port to loopback
# (docker run -p 127.0.0.1:8080:8080) unless you mean to expose it.
ENV SUBFDC_HOST=0.0.0.0 \
    SUBFDC_PORT=8080 \
    SUBFDC_DATA_DIR=/var/lib/subfdc/data
# The jobs database (SQLite, WAL) and plot files: mount a volume here to keep jobs across
# containers (docker/compose.yaml does). The folder exists and belongs to subfdc before VOLUME,
# so a new volume starts with that owner, not root's.
VOLUME ["/var/lib/subfdc/data"]
EXPOSE 8080
HEALTHCHECK --interval=30s --timeout=5s --start-period=5s --retries=3 \
  CMD ["subfdc-server", "--healthcheck"]
# SIGTERM drains: running jobs get --shutdown-grace-s (10 s) before they are cancelled.
STOPSIGNAL SIGTERM
ENTRYPOINT ["subfdc-server"]
