# copo image: the three executables (copo, copo-learner, copo-worker) on Debian 12.
#
#   docker build -f deploy/Dockerfile -t copo:0.1 .            (from the repository root)
#   docker build -f deploy/Dockerfile --build-arg WITH_FFMPEG=1 -t copo:0.1 .
#   docker build -f deploy/Dockerfile --build-arg WITH_PLOTS=0 -t copo:0.1 .   (no matplotlib)
#
# Stage 1 builds with the project's own scripts; stage 2 holds only the shared libraries
# the binaries link (libbullet, libzmq5 with CURVE via libsodium, libprotobuf32, OpenBLAS,
# Cairo), the experiment files and the plotting script (share/copo), Debian's
# python3-matplotlib and python3-pandas for `copo plot` / `copo experiment` unless
# WITH_PLOTS=0, and, when WITH_FFMPEG=1, ffmpeg for `copo render --video`. Nothing but Debian
# packages is downloaded. The build context must not carry build*/ folders (a CMake cache
# from another path breaks the configure step): Dockerfile.dockerignore next to this file
# leaves them out, and the rm below covers builders that ignore it.

FROM debian:12 AS build
ENV DEBIAN_FRONTEND=noninteractive
WORKDIR /src
# Dependencies first, so that editing the sources does not reinstall them.
COPY scripts/install_deps.sh scripts/install_deps.sh
RUN bash scripts/install_deps.sh && rm -rf /var/lib/apt/lists/*
COPY . .
RUN rm -rf build && bash scripts/build.sh \
 && install -d /opt/copo/bin \
 && install -m 0755 build/bin/copo build/bin/copo-learner build/bin/copo-worker /opt/copo/bin/

FROM debian:12-slim AS runtime
ARG WITH_FFMPEG=0
ARG WITH_PLOTS=1
ENV DEBIAN_FRONTEND=noninteractive
RUN apt-get update -qq \
 && apt-get install -y -qq --no-install-recommends \
      libbullet3.24 libzmq5 libprotobuf32 libopenblas0 libcairo2 fonts-dejavu-core \
      libyaml-cpp0.7 \
 && if [ "$WITH_FFMPEG" = 1 ]; then apt-get install -y -qq --no-install-recommends ffmpeg; fi \
 && if [ "$WITH_PLOTS" = 1 ]; then apt-get install -y -qq --no-install-recommends \
      python3 python3-matplotlib python3-pandas; fi \
 && rm -rf /var/lib/apt/lists/*
# copo finds copo-learner and copo-worker next to itself, so the three stay together.
COPY --from=build /opt/copo/bin/ /usr/local/bin/
# `copo plot` and `copo experiment` look in ../share/copo next to the binary.
COPY plot/ /usr/local/share/copo/plot/
COPY data/published_success.csv /usr/local/share/copo/data/published_success.csv
COPY experiments/ /usr/local/share/copo/experiments/
# Fails the build here, not at run time, if a shared library is missing.
RUN ! ldd /usr/local/bin/copo /usr/local/bin/copo-learner /usr/local/bin/copo-worker \
      | grep "not found"
RUN useradd --uid 10001 --create-home --shell /usr/sbin/nologin copo \
 && install -d -o copo -g copo /results
USER copo
WORKDIR /home/copo
# 5555: fragments (PULL), 5556: weights (PUB), with learner_port: 5555 in the trial.
EXPOSE 5555 5556
CMD ["copo", "--help"]
