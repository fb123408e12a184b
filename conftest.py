"""Test isolation for every test of the workspace (package tests and tests/).

Each pytest run reserves its own ROS_DOMAIN_ID (domain_coordinator) and keeps discovery on
localhost, so parallel runs and stray nodes never cross. Node processes started by tests
inherit this environment.
"""

import os

import pytest


@pytest.fixture(scope="session", autouse=True)
def ros_isolation():
    import domain_coordinator

    with domain_coordinator.domain_id() as domain:
        old = {k: os.environ.get(k) for k in ("ROS_DOMAIN_ID", "ROS_AUTOMATIC_DISCOVERY_RANGE")}
        os.environ["ROS_DOMAIN_ID"] = str(domain)
        os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
        yield domain
        for key, value in old.items():
            if value is None:
                os.environ.pop(key, None)
            else:
                os.environ[key] = value
