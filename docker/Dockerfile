# prefpush server on Debian 12. A direct transcription of README command (a), `bash .ci/start`:
# install the Debian packages (.ci/install-deps), build the release variant (.ci/build), run
# `prefpush serve`. No Docker engine runs on the development machines, so this file is kept a
# line-by-line copy of those steps rather than tested here.
#
#   docker build -f docker/Dockerfile -t prefpush .
#   docker run -p 8080:8080 -v prefpush-data:/data prefpush
FROM debian:12

WORKDIR /src/prefpush
COPY . .

# .ci/install-deps
RUN bash .ci/install-deps && rm -rf /var/lib/apt/lists/*

# .ci/build build/release
RUN mkdir -p build && bash .ci/build build/release

# .ci/web-deps: ECharts for the web UI (web/node_modules)
RUN bash .ci/web-deps

# .ci/start: exec build/release/server/prefpush serve "$@". In a container the server must listen
# on all interfaces; plain HTTP there is only for a TLS-terminating proxy in front (--insecure), or
# mount a certificate and pass --tls-cert/--tls-key instead.
VOLUME /data
EXPOSE 8080
ENTRYPOINT ["build/release/server/prefpush", "serve", "--db", "/data/prefpush.db", "--web", "/src/prefpush/web"]
CMD ["--host", "0.0.0.0", "--port", "8080", "--insecure"]
