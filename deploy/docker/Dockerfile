# syntax=docker/dockerfile:1
# The farm co-simulation image: every process of a run (plant, turbine agent, farm controller,
# recorder) from one image, the role chosen by the command (entrypoint farm-role):
#
#   docker run --rm farmsim:latest help
#   docker run --rm farmsim:latest farmsim run /opt/farmsim/configs/scenarios/dtu10mw_quick.yaml \
#       --transport inproc --out /tmp/r --no-plots
#   docker run --rm -v $PWD/configs:/opt/farmsim/configs:ro farmsim:latest agent --turbine-id 2 \
#       --scenario /opt/farmsim/configs/scenarios/farm_row5_derate_upstream.yaml \
#       --network peers --peers plant,farm-controller,recorder,agent-1,agent-2,...
#
# `farmsim deploy compose|k8s SCENARIO --out DIR` writes the whole deployment (docs/deployment.md).
#
# Build from the project's source tree (BuildKit reads deploy/docker/Dockerfile.dockerignore):
#   docker build -f deploy/docker/Dockerfile -t farmsim:latest .
# or with deploy/build-image, which also builds from executables already built on a Debian 12
# host (`--binaries DIR`, no compiler in the build). podman (buildah) needs BINARIES_STAGE given
# with --build-arg even for its default: it picks the stages to build from the given values only.
#
# Stages: `build` installs the toolchain and every dependency with scripts/setup (Debian 12
# packages, as on a developer's machine) and builds the four executables; `prebuilt` takes them
# from the build context instead (deploy/build-image --binaries lays it out: prebuilt/bin/ the
# four executables, prebuilt/runtime-packages.txt computed on the host, configs/); `binaries` is
# the one of the two that BINARIES_STAGE names (the other is not built); `runtime` is Debian 12
# slim with only the shared libraries they load (found by deploy/docker/runtime-packages.sh), the
# executables, the project's configs (defaults; deployments mount theirs read-only over them),
# the entrypoint and the health check, run as the non-root user farm (uid/gid 10001).
# FARM_DATA_ROOT=/opt/farmsim: executables built elsewhere (their source tree compiled in as the
# data root) find the image's configs, e.g. the default AGC signal.
ARG DEBIAN_IMAGE=debian:12-slim
ARG BINARIES_STAGE=build

FROM ${DEBIAN_IMAGE} AS build
ENV DEBIAN_FRONTEND=noninteractive
COPY scripts/setup /opt/farmsim/scripts/setup
RUN /opt/farmsim/scripts/setup && rm -rf /var/lib/apt/lists/*
# The source tree sits where the runtime stage has its data: FARM_SOURCE_DIR and FARM_DATA_ROOT
# are compiled in (configs/, the AGC test signal), so /opt/farmsim/configs is found at run time.
COPY . /opt/farmsim
ARG BUILD_JOBS=""
RUN cmake -S /opt/farmsim -B /tmp/build -G Ninja -DCMAKE_BUILD_TYPE=Release \
        -DFARM_BUILD_TESTS=OFF -DFARM_BUILD_BENCH=OFF \
 && cmake --build /tmp/build --target farmsim ${BUILD_JOBS:+-j ${BUILD_JOBS}} \
 && mkdir -p /opt/farmsim/bin \
 && install -m 0755 /tmp/build/farmsim/farmsim /tmp/build/farmsim/farm_plant \
        /tmp/build/farmsim/turbine_agent /tmp/build/farmsim/farm_controller /opt/farmsim/bin/ \
 && sh /opt/farmsim/deploy/docker/runtime-packages.sh /opt/farmsim/bin/* \
        > /opt/farmsim/runtime-packages.txt \
 && echo "runtime packages:" $(cat /opt/farmsim/runtime-packages.txt) \
 && rm -rf /tmp/build

FROM scratch AS prebuilt
COPY prebuilt/runtime-packages.txt /opt/farmsim/runtime-packages.txt
COPY prebuilt/bin/ /opt/farmsim/bin/
COPY configs/ /opt/farmsim/configs/

FROM ${BINARIES_STAGE} AS binaries

FROM ${DEBIAN_IMAGE} AS runtime
ENV DEBIAN_FRONTEND=noninteractive
COPY --from=binaries /opt/farmsim/runtime-packages.txt /opt/farmsim/runtime-packages.txt
RUN apt-get update -q \
 && xargs apt-get install -y -q --no-install-recommends < /opt/farmsim/runtime-packages.txt \
 && rm -rf /var/lib/apt/lists/*
COPY --from=binaries /opt/farmsim/bin/ /opt/farmsim/bin/
COPY --from=binaries /opt/farmsim/configs/ /opt/farmsim/configs/
COPY deploy/docker/farm-role.sh /opt/farmsim/bin/farm-role
COPY deploy/docker/farm-healthcheck.sh /opt/farmsim/bin/farm-healthcheck
RUN chmod 0755 /opt/farmsim/bin/* \
 && chmod -R a+rX,go-w /opt/farmsim \
 && groupadd --system --gid 10001 farm \
 && useradd --system --uid 10001 --gid farm --home-dir /nonexistent --no-create-home \
        --shell /usr/sbin/nologin farm \
 && install -d -o farm -g farm -m 0755 /results \
 && for exe in farmsim farm_plant turbine_agent farm_controller; do \
        if ldd /opt/farmsim/bin/$exe | grep 'not found'; then exit 1; fi; \
        /opt/farmsim/bin/$exe --help > /dev/null || exit 1; \
    done
ENV PATH=/opt/farmsim/bin:/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
    FARM_SERVICE_DIR=/opt/farmsim/bin \
    FARM_DATA_ROOT=/opt/farmsim
LABEL org.opencontainers.image.title="farmsim" \
      org.opencontainers.image.description="Wind-farm co-simulation over DDS (role by command)" \
      org.opencontainers.image.base.name="debian:12-slim"
USER 10001:10001
WORKDIR /results
# Healthy while the process has its DDS participant (or, with FARM_AFTER_RUN=idle, after a run
# that completed); the start period covers waiting for the other containers' names.
HEALTHCHECK --interval=10s --timeout=5s --start-period=120s --retries=3 CMD ["farm-healthcheck"]
ENTRYPOINT ["farm-role"]
CMD ["help"]
