"""Setup of the ament_python package avar_ros."""
from glob import glob

from setuptools import find_packages, setup

package_name = 'avar_ros'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(include=[package_name, package_name + '.*']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/config', glob('config/*.yaml') + glob('config/*.xml')),
        ('share/' + package_name + '/launch', glob('launch/*.py')),
        ('share/' + package_name + '/models', glob('models/*')),
        ('share/' + package_name + '/data', glob('data/*')),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='avar_ros developers',
    maintainer_email='avar@example.com',
    description='Audio-visual kitchen activity recognition as ROS 2 nodes.',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'pose_refiner_node = avar_ros.nodes.pose_refiner_node:main',
            'vision_node = avar_ros.nodes.vision_node:main',
            'audio_node = avar_ros.nodes.audio_node:main',
            'fusion_node = avar_ros.nodes.fusion_node:main',
            'sensor_sim_node = avar_ros.nodes.sensor_sim_node:main',
            'speech_node = avar_ros.nodes.speech_node:main',
            'markers_node = avar_ros.nodes.markers_node:main',
            'avar_all_node = avar_ros.nodes.all_in_one:main',
            'avar = avar_ros.cli.main:main',
        ],
    },
)
