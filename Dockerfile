# graspd: build with cargo, run as a non-root user on a slim base.
# (Not built on the development machine, which reaches no image registry.)
FROM rust:1.95-slim-bookworm AS build
# Nothing but the toolchain (and its C compiler): graspd's build runs no bindgen.
WORKDIR /src
COPY . .
RUN cargo build --release --locked --bin graspd

FROM debian:bookworm-slim
RUN apt-get update \
 && apt-get install -y --no-install-recommends curl ca-certificates \
 && rm -rf /var/lib/apt/lists/* \
 && useradd --system --uid 10001 --home-dir /var/lib/graspd --shell /usr/sbin/nologin graspd \
 && mkdir -p /var/lib/graspd && chown graspd:graspd /var/lib/graspd
COPY --from=build /src/target/release/graspd /usr/local/bin/graspd
USER graspd
ENV GRASPD_ADDR=0.0.0.0:8080 \
    GRASPD_DATA_DIR=/var/lib/graspd \
    GRASPD_JSON_LOGS=true
VOLUME /var/lib/graspd
EXPOSE 8080
HEALTHCHECK --interval=10s --timeout=2s --start-period=5s --retries=3 \
  CMD curl -fsS http://127.0.0.1:8080/healthz || exit 1
ENTRYPOINT ["graspd"]
CMD ["serve"]
