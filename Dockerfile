# The official grader in a container: Debian with Mesa's llvmpipe, the same
# packages `.ci/run` installs, and the project built, so that a student on any
# system grades with exactly the pixels the course grades with.
#
#   docker build -t labs .
#   docker run --rm -v "$PWD:/submission:ro" -v "$PWD/out:/out" labs \
#       grade normal_mapping --submission /submission --out /out
#
# The image's Rust is the one the project is tested with; the toolchain stays in
# the image because `--submission` builds the student's crates there.
FROM rust:1.95-bookworm

RUN apt-get update -q \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends \
      libegl1 libegl-mesa0 libgl1-mesa-dri libgles2 g++ pkg-config \
 && rm -rf /var/lib/apt/lists/*

WORKDIR /labs
COPY . .
RUN cargo build --release --locked \
 && ./target/release/labs grade --reference --out /tmp/reference \
 && rm -rf /tmp/reference

ENTRYPOINT ["/labs/target/release/labs"]
CMD ["list"]
