<?xml version="1.0"?>
<scenario>
  <agent x="0" y="0"/>
</scenario>
