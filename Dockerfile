# connctl as a container: build with Debian's OpenBLAS, run as a non-root
# user on a slim image. (Not built in CI here: no container runtime on the
# test machines; `make deploy-check` validates the Kubernetes manifests.)
FROM rust:1-bookworm AS build
RUN apt-get update -qq && apt-get install -y -qq --no-install-recommends libopenblas-dev pkg-config \
    && rm -rf /var/lib/apt/lists/*
WORKDIR /src
COPY . .
RUN cargo build --release --locked && strip target/release/connctl

FROM debian:bookworm-slim
RUN apt-get update -qq && apt-get install -y -qq --no-install-recommends libopenblas0-pthread curl ca-certificates \
    && rm -rf /var/lib/apt/lists/* \
    && useradd --system --uid 10001 --no-create-home connctl
COPY --from=build /src/target/release/connctl /usr/local/bin/connctl
USER 10001
EXPOSE 8080
# Off loopback connctl refuses to serve without tokens: give it
# CONNCTL_TOKENS or CONNCTL_TOKENS_FILE (a mounted secret).
ENV CONNCTL_BIND=0.0.0.0:8080 CONNCTL_DRAIN_MS=5000
HEALTHCHECK --interval=10s --timeout=2s --retries=3 CMD curl -fsS http://127.0.0.1:8080/readyz || exit 1
ENTRYPOINT ["connctl", "serve"]
