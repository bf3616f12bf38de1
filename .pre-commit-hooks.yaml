# pre-commit hooks (https://pre-commit.com): pre-commit builds urdf-tool from
# this repository with cargo (language: rust). Each staged robot file is
# checked with the urdf-tool.toml found above it.
- id: urdf-tool-validate
  name: urdf-tool validate
  description: Located checks of URDF and xacro robot descriptions (static checks; no round trip)
  entry: urdf-tool validate --no-round-trip --format concise
  language: rust
  files: \.(urdf|xacro)$
  exclude: \.srdf\.xacro$
- id: urdf-tool-fix
  name: urdf-tool validate --fix
  description: Apply the safe fixes to staged robot files, then report what is left
  entry: urdf-tool validate --fix --no-round-trip --format concise
  language: rust
  files: \.(urdf|xacro)$
  exclude: \.srdf\.xacro$
