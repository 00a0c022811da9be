"""The granularisation experiment: an intact pack of floes frozen together by joints
(``bond_style floe/joint``) broken by a wind stress into floe aggregates
(spec: pack-ice fracture). Its modules: joints (the joint law and its theory),
pack (the bonded pack), and the reduction of broken joints."""
