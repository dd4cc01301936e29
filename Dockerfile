# The rubsim image of tools/k8s (Kubernetes), or for any container runtime:
#   docker build -t rubsim:0.1.0 .
#   docker run --rm --user "$(id -u):$(id -g)" -v "$PWD/data:/data" rubsim:0.1.0 \
#       rubsim generate /opt/rubsim/scenarios/default.toml --out /data/demo --count 10
# Build stage: a release build with the locked dependencies.
FROM rust:1.95-bookworm AS build
WORKDIR /src
COPY . .
RUN cargo build --release --locked --bin rubsim

# Run stage: the binary (it needs only glibc and libgcc, both in
# debian-slim) and the scenarios, run as an unprivileged user.
FROM debian:bookworm-slim
COPY --from=build /src/target/release/rubsim /usr/local/bin/rubsim
COPY scenarios /opt/rubsim/scenarios
RUN useradd --uid 10001 --user-group --no-create-home rubsim
USER 10001
WORKDIR /data
CMD ["rubsim", "--help"]
