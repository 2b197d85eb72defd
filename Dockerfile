# The anchor server image. With docker-compose.yml it runs against the official MongoDB
# image, so the embedded FerretDB (and Go) are not needed here.
FROM python:3.11-slim

ENV PYTHONDONTWRITEBYTECODE=1 \
    PYTHONUNBUFFERED=1 \
    PIP_NO_CACHE_DIR=1 \
    ANCHOR_VAR_DIR=/var/lib/anchor-server \
    NLTK_DATA=/var/lib/anchor-server/nltk_data

# libusb: open3d imports it; libgl/libglib: OpenCV's runtime needs.
RUN apt-get update \
    && apt-get install -y --no-install-recommends libusb-1.0-0 libgomp1 libglib2.0-0 \
    && rm -rf /var/lib/apt/lists/*

WORKDIR /app
COPY pyproject.toml README.md ./
COPY anchoring anchoring
COPY semantic semantic
COPY server server
COPY dialogue_bridge dialogue_bridge
COPY grammars grammars
COPY scripts scripts
RUN pip install ".[open3d]"

# Offline resources are fetched at build time, never at run time.
RUN python scripts/provision_wordnet.py --dest "$NLTK_DATA" --cache /tmp/cache \
    && python -m semantic.lexicon_cache \
    && python -m anchoring.grounding.convert_efficientnet \
        --out "$ANCHOR_VAR_DIR/models/efficientnet_lite0.onnx" --cache /tmp/cache \
    && rm -rf /tmp/cache

EXPOSE 9090
HEALTHCHECK --interval=10s --timeout=5s --start-period=60s \
    CMD python -c "import urllib.request,sys; sys.exit(urllib.request.urlopen('http://127.0.0.1:9090/health').status != 200)"
CMD ["anchor-server", "run"]
