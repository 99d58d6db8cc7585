---
# reno (https://docs.openstack.org/reno/): one note per user-visible change, `reno new SLUG`.
encoding: utf8
default_branch: main
