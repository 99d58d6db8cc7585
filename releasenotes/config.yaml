---
# reno (https://docs.openstack.org/reno/): one note per user-visible change, `reno new SLUG`.
encoding: utf8
default_branch: main
collapse_pre_releases: true
sections:
  - [prelude, Prelude]
  - [features, New Features]
  - [upgrade, Upgrade Notes]
  - [deprecations, Deprecation Notes]
  - [fixes, Bug Fixes]
  - [other, Other Notes]
