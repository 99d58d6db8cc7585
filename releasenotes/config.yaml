---
# reno (https://docs.openstack.org/reno/): one note per user-visible change, `reno new SLUG`.
encoding: utf8
default_branch: main
# No release is tagged yet: the notes so far make up 0.1.0.
unreleased_version_title: "0.1.0 (unreleased)"
