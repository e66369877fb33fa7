"""The embedded Redis stays bounded (issue 9 item 3): retention of records, jobs, plans
and queues; the append-only file is rewritten; clients wait while Redis loads."""

from __future__ import annotations

import os
import threading

import pytest
import redis
from bus_support import GOOD, wait_until
from redis.backoff import NoBackoff
from redis.retry import Retry

from langrobot.bus import client
from langrobot.bus.connection import AOF_REWRITE_MIN_BYTES, BusConfig, Connection, EmbeddedServer
from langrobot.bus.executor_service import ExecutorService
from langrobot.bus.planner_service import PlannerService
from langrobot.errors import BusError


def test_old_records_jobs_and_plans_are_removed_and_queues_hold_only_pending_work(
    conn, make_planner, make_executor
):
    planner = PlannerService(conn, make_planner(), block_ms=0)
    executor = ExecutorService(
        conn, make_executor(), block_ms=0, json_channel=None, lock_wait_s=0, records_keep=3
    )
    jobs = [client.submit(conn, "nonsense") for _ in range(4)]
    jobs.append(client.submit(conn, GOOD.format("green", "red")))
    for _ in jobs:
        assert planner.run_once() == 1 and executor.run_once() == 1
    k, c = conn.keys, conn.client
    assert [r["bus"]["id"] for r in client.records(conn)] == jobs[2:]
    for gone in jobs[:2]:
        assert not c.exists(k.record(gone), k.job(gone), k.plan(gone))
    for kept in jobs[2:]:
        assert c.exists(k.record(kept), k.job(kept), k.plan(kept)) == 3
        assert 0 < c.ttl(k.record(kept)) <= 30 * 24 * 3600  # and an age limit
    assert c.xlen(k.instructions) == 0 and c.xlen(k.plans) == 0  # handled entries deleted
    assert not c.exists(k.attempts)
    assert client.get_record(conn, jobs[-1])["status"] == "succeeded"
    executor.close()


def _aof_size(c: redis.Redis) -> int:
    return int(c.info("persistence")["aof_current_size"])


def test_a_grown_append_only_file_is_rewritten_when_the_server_starts(own_embedded_dir):
    cfg = BusConfig(redis_dir=str(own_embedded_dir), keep_embedded=True)
    first = Connection(cfg).open()
    value = "x" * 1000
    for _ in range(3):  # about 9 MB of writes for about 3 MB of data
        pipe = first.client.pipeline(transaction=False)
        for i in range(3000):
            pipe.set(f"junk:{i}", value)
        pipe.execute()
    # with appendfsync everysec Redis may hold the appended writes back while a slow
    # fsync runs (a loaded machine), so the file reaches its size a little later
    wait_until(
        lambda: _aof_size(first.client) > 2 * AOF_REWRITE_MIN_BYTES,
        timeout=30,
        what="the appended writes to reach the file",
    )
    grown = _aof_size(first.client)
    first.embedded.shutdown()
    first.close()
    second = Connection(cfg).open()  # starts the server again: it rewrites the file
    wait_until(
        lambda: (
            not int(second.client.info("persistence")["aof_rewrite_in_progress"])
            and _aof_size(second.client) < grown / 2
        ),
        timeout=30,
        what="the AOF rewrite",
    )
    assert second.client.get("junk:7") == value  # nothing lost
    second.embedded.shutdown()
    second.close()


def test_a_client_waits_while_redis_loads_its_data(own_embedded_dir):
    cfg = BusConfig(redis_dir=str(own_embedded_dir), keep_embedded=True)
    conn = Connection(cfg).open()
    pipe = conn.client.pipeline(transaction=False)
    # large incompressible values, about 60 MB on disk: Redis answers clients (LOADING)
    # only between chunks of the file it loads, so many chunks give many answers
    for i in range(3_000):
        pipe.set(f"k{i}", os.urandom(10_000).hex())
    pipe.execute()
    last = conn.client.get("k2999")
    wait_until(
        lambda: not int(conn.client.info("persistence")["aof_rewrite_in_progress"]),
        what="Redis's own AOF rewrite",
    )
    conn.client.bgrewriteaof()  # an RDB preamble: the loader below is slowed per key
    wait_until(
        lambda: (
            int(conn.client.info("persistence")["aof_base_size"]) > 0
            and not int(conn.client.info("persistence")["aof_rewrite_in_progress"])
        ),
        what="the AOF rewrite",
    )
    conn.embedded.shutdown()
    conn.close()

    server = EmbeddedServer(str(own_embedded_dir))
    # 2 ms per key: about 6 s of loading, answered LOADING about 8 times; a client
    # that does not wait (one ping and redis-py's one quick retry) gives up
    slow = server.config_text() + "key-load-delay 2000\n"
    server.config_text = lambda: slow  # type: ignore[method-assign]
    starter = threading.Thread(target=server.ensure_running)
    starter.start()
    probe = redis.Redis(
        unix_socket_path=server.socket_path, socket_connect_timeout=1, retry=Retry(NoBackoff(), 0)
    )

    def loading() -> bool:
        try:
            probe.ping()
        except redis.BusyLoadingError:
            return True
        except redis.ConnectionError:
            pass
        return False

    try:
        wait_until(loading, timeout=30, what="the server to be loading")
        # the control: with no time to wait, opening fails, and says why (not "cannot
        # reach"): the server is loading now, and the wait is bounded (a client that
        # does not wait fails here with another message, one that waits for ever hangs)
        with pytest.raises(BusError, match="is still loading its data after 0 s"):
            Connection(cfg).open(loading_timeout=0)
        assert server.is_running()  # a failed open leaves a server it did not start
        joined = Connection(cfg).open()  # must wait, not fail with "cannot reach"
        assert joined.client.get("k2999") == last
        joined.close()
    finally:
        starter.join(30)
        probe.close()
        server.shutdown()
