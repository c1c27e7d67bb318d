"""The S3-compatible endpoint of the storage tests: a moto server on a free loopback port.

One home for the environment that points pyarrow (and so Tune, the commands a test starts and the
test's own reads) at it; the `moto_s3` fixture (tests/conftest.py) serves it.
"""

from __future__ import annotations

from pathlib import Path

BUCKET = "runs"  # the one bucket made on each server
CREDENTIALS = {"AWS_ACCESS_KEY_ID": "testing", "AWS_SECRET_ACCESS_KEY": "testing", "AWS_DEFAULT_REGION": "us-east-1"}


class MotoS3:
    """A started moto server with BUCKET in it, and `env`: the credentials, the endpoint and the
    stage (this machine's mirror of the bucket, under `stage`). `stop` takes the endpoint away and
    `start` brings it back on the same port, the buckets kept (moto keeps them in this process)."""

    def __init__(self, stage: Path) -> None:
        import boto3

        from rllib_office.storage import STAGE_ENV

        self._server = self._serve(0)
        host, self.port = self._server.get_host_and_port()
        self.env = {**CREDENTIALS, "AWS_ENDPOINT_URL": f"http://{host}:{self.port}", STAGE_ENV: str(stage)}
        client = boto3.client(
            "s3",
            endpoint_url=self.env["AWS_ENDPOINT_URL"],
            region_name=CREDENTIALS["AWS_DEFAULT_REGION"],
            aws_access_key_id=CREDENTIALS["AWS_ACCESS_KEY_ID"],
            aws_secret_access_key=CREDENTIALS["AWS_SECRET_ACCESS_KEY"],
        )
        client.create_bucket(Bucket=BUCKET)

    @staticmethod
    def _serve(port: int):
        from moto.server import ThreadedMotoServer

        server = ThreadedMotoServer(ip_address="127.0.0.1", port=port, verbose=False)
        server.start()
        return server

    def stop(self) -> None:
        if self._server is not None:
            self._server.stop()
            self._server = None

    def start(self) -> None:
        if self._server is None:
            self._server = self._serve(self.port)
