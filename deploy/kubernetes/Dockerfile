# The caustica command line for the cluster's pods: Debian 12 and the project's own set-up.
#   docker build -f deploy/kubernetes/Dockerfile -t caustica:latest .
FROM debian:12
RUN apt-get update -qq && apt-get install -y -qq --no-install-recommends ca-certificates git sudo && rm -rf /var/lib/apt/lists/*
COPY . /src/caustica
RUN cd /src/caustica && ./run.sh build && install -m 755 build/bin/caustica /usr/local/bin/caustica
WORKDIR /work
